#pragma once
// The coupled simulation (the paper's front tracking): capsules in the
// wall-bounded shear flow, coupled by the immersed boundary.
//
// One step (explicit, second order for Stokes flow):
//   1. membrane forces F_I at the control points X^n of every capsule;
//   2. spread F onto the three face grids (ib::spread);
//   3. fluid: one steady Stokes solve (Re = 0) or one Navier-Stokes step (Re > 0);
//   4. interpolate the velocity at the control points, U^n;
//   5. X^{n+1} = X^n + dt (3/2 U^n - 1/2 U^{n-1})  (Adams-Bashforth 2; Euler on the first step).
// The control points are the Lagrangian markers (method notes 10). A step
// that produces a non-finite velocity, or moves a marker more than half a
// grid cell, stops the run with a NumericalError saying so.
#include <memory>
#include <string>
#include <vector>

#include "capsflow/analysis/taylor_deformation.hpp"
#include "capsflow/config/config.hpp"
#include "capsflow/fluid/diagnostics.hpp"
#include "capsflow/fluid/navier_stokes.hpp"
#include "capsflow/fluid/stokes.hpp"
#include "capsflow/ib/lattice.hpp"
#include "capsflow/sim/capsule.hpp"

namespace capsflow::sim {

// The default time step: the smallest of
//   Ca h            (in-plane elasticity: relaxation time mu h / G_s),
//   h^3 / kappa_B   (bending: mu h^3 / kappa_B),
//   0.25 h / (Ly/2) (a marker at the wall speed moves h/4 per step; also the
//                    advective limit of Navier-Stokes),
// with h the smallest grid spacing, then shortened so that t_end is a whole
// number of steps. The immersed boundary filters membrane modes finer than
// the grid, so h, not the mesh edge, sets the limits. The factors were set by
// experiment: at 32^3 and 64^3 with 1280 and 5120 elements, runs stay stable
// at twice the elastic and bending limits (docs/coupling.md).
struct StepEstimate {
  double dt, elastic, bending, advective, dx;
};
StepEstimate stable_time_step(const config::Config& cfg, const std::vector<Capsule>& capsules);

struct CapsuleRow {
  analysis::CapsuleShape shape;
  double energy = 0;     // membrane energy [mu shear rate a^3]
  double max_force = 0;  // max |F_I| [mu shear rate a^2]
};

class Simulation {
 public:
  Simulation(const config::Config& cfg, int threads);

  void step();
  double time() const { return t_; }
  long steps() const { return steps_; }
  long total_steps() const { return total_steps_; }
  double dt() const { return dt_; }
  const StepEstimate& estimate() const { return estimate_; }
  const std::vector<Capsule>& capsules() const { return capsules_; }
  const fluid::Grid& grid() const { return grid_; }
  const fluid::FlowField& flow() const;

  fluid::FluidDiagnostics fluid_diagnostics() const;
  std::vector<CapsuleRow> capsule_rows() const;
  // Volume of each capsule's limit surface at t = 0 [a^3].
  const std::vector<double>& initial_volumes() const { return initial_volume_; }

 private:
  void spread_forces();
  void interpolate_velocities();

  config::Config cfg_;
  fluid::Grid grid_;
  std::unique_ptr<fluid::StokesSolver> stokes_;
  std::unique_ptr<fluid::NavierStokes> ns_;
  fluid::StaggeredVector f_;
  fluid::FlowField stokes_flow_;
  ib::Lattice lattice_[3];
  std::vector<Capsule> capsules_;
  std::vector<double> values_, component_;  // scratch, sized once
  std::vector<std::string> marker_names_;   // "capsule c control point", for error messages
  mutable std::vector<subdivision::SurfaceJet> jets_;  // scratch for diagnostics
  std::vector<double> initial_volume_;
  StepEstimate estimate_{};
  double t_ = 0, dt_ = 0;
  long steps_ = 0, total_steps_ = 0;
};

}  // namespace capsflow::sim
