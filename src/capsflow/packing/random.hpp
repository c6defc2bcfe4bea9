#pragma once
// Reproducible random numbers for the packing: std::mt19937_64, whose output
// sequence the C++ standard fixes, turned into uniform reals by our own
// arithmetic (std::uniform_real_distribution's algorithm is left to the
// library, so the same seed could give other packings on another compiler).
#include <cstdint>
#include <random>

namespace capsflow::packing {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1): the top 53 bits of one 64-bit draw times 2^-53.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace capsflow::packing
