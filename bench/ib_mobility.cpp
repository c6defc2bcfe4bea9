// The immersed boundary's mobility of a sphere against the grid spacing, plain and with the
// velocity correction (sim/sphere_mobility.hpp, ib/velocity_correction.hpp; issue #20).
//
//   build/release/bench/ib_mobility [level=5] [sizes...]      (default sizes 32 48 64 96 128 160)
//
// The paper's 10a box; the mesh is fixed and fine, so the sequence is the grid's. Results are
// in docs/coupling.md, "The velocity correction".
#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <vector>

#include "capsflow/sim/sphere_mobility.hpp"

using namespace capsflow;

int main(int argc, char** argv) {
  const int level = argc > 1 ? std::atoi(argv[1]) : 5;
  std::vector<int> sizes;
  for (int i = 2; i < argc; ++i) sizes.push_back(std::atoi(argv[i]));
  if (sizes.empty()) sizes = {32, 48, 64, 96, 128, 160};
  for (const auto& spec : ib::kernel_table) {
    fmt::print("kernel {} (beta {}, gamma {}), mesh level {} ({} elements), box 10a\n", spec.name, spec.second_moment,
               spec.kink_coefficient, level, 20 << (2 * level));
    fmt::print("{:>5} {:>9} | {:>9} {:>9} | {:>9} {:>9} | {:>9} {:>9}\n", "n", "h [a]", "n none", "t none",
               "n smooth", "t smooth", "n full", "t full");
    for (int n : sizes) {
      const sim::SphereMobility r = sim::sphere_mobility(n, 10.0, level, spec.kernel, 2);
      fmt::print("{:5d} {:9.5f} | {:9.6f} {:9.6f} | {:9.6f} {:9.6f} | {:9.6f} {:9.6f}\n", n, 10.0 / n, r.normal,
                 r.tangential, r.normal_smoothing, r.tangential_smoothing, r.normal_corrected, r.tangential_corrected);
      std::fflush(stdout);
    }
  }
}
