#include "capsflow/sim/viscosity_contrast.hpp"

#include <algorithm>

namespace capsflow::sim {

ViscosityContrast viscosity_contrast(const config::Config& cfg) {
  ViscosityContrast v;
  for (const auto& c : cfg.capsules) {
    v.mu_min = std::min(v.mu_min, c.viscosity_ratio);
    v.mu_max = std::max(v.mu_max, c.viscosity_ratio);
  }
  return v;
}

fluid::KrylovOptions krylov_options(const config::Config& cfg) {
  return {cfg.solver.krylov_tolerance, cfg.solver.krylov_max_iterations, cfg.solver.krylov_restart,
          cfg.solver.krylov_guess == config::KrylovGuess::previous};
}

}  // namespace capsflow::sim
