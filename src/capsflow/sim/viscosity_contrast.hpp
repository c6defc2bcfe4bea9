#pragma once
// What a case's viscosity ratios ask of the fluid solver: whether some capsule has lambda != 1 (the
// variable-viscosity GMRES of fluid/viscosity.hpp, with the indicator of sim/indicator.hpp), the
// preconditioner viscosity mu0 for the range [min(1, lambda_c), max(1, lambda_c)], and the GMRES
// options of [solver]. One place for the whole-grid Simulation and the slabs' SlabCoupling.
#include "capsflow/config/config.hpp"
#include "capsflow/fluid/viscosity.hpp"

namespace capsflow::sim {

struct ViscosityContrast {
  double mu_min = 1, mu_max = 1;  // the range of the two fluids' viscosities [outer viscosity]
  bool any() const { return mu_min != 1.0 || mu_max != 1.0; }
  double mu0() const { return fluid::preconditioner_viscosity(mu_min, mu_max); }
};

ViscosityContrast viscosity_contrast(const config::Config& cfg);
fluid::KrylovOptions krylov_options(const config::Config& cfg);

}  // namespace capsflow::sim
