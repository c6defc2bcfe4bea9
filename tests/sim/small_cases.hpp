#pragma once
// Small versions of the shipped cases for tests that step a whole simulation and measure
// something about the step itself (allocations, parallel regions), not its physics.
#include <string>
#include <vector>

#include "capsflow/config/loader.hpp"

namespace capsflow::test_cases {

// The built-in default case in an 8a box on 24^3 cells with a level-2 mesh, plus `o`.
inline config::Config small_builtin(std::vector<std::string> o) {
  o.insert(o.end(), {"domain.size=[8.0, 8.0, 8.0]", "grid.cells=[24, 24, 24]", "capsule[0].level=2", "time.t_end=1.0"});
  return config::build(config::builtin_default(o));
}

}  // namespace capsflow::test_cases
