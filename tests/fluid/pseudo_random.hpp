#pragma once
// The same pseudo-random value in [-1, 1) on every MPI rank, from an index and a salt alone
// (splitmix64), for fields that the tests of the slab solvers give the whole grid and the slabs alike.
#include <cstdint>

namespace capsflow::test_fields {

inline double value_at(std::uint64_t i, std::uint64_t salt) {
  std::uint64_t z = i * 0x9E3779B97F4A7C15ull + salt;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53 * 2.0 - 1.0;
}

}  // namespace capsflow::test_fields
