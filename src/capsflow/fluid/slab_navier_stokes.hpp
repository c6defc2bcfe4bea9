#pragma once
// The Navier-Stokes step of navier_stokes.hpp on a fluid cut into slabs of y-levels over MPI ranks
// (slab.hpp): the velocity's halo levels (one on each side, slab_halo.hpp), the explicit part on
// this rank's levels (momentum_rhs.hpp, the same kernel as the whole grid's), the coupled implicit
// solve on slabs (slab_stokes.hpp, alpha = Re/dt), the walls' part added. Bitwise the whole grid's
// step level by level under the conditions of slab_stokes.hpp. Every call is collective.
//
// With variable viscosity (enable_variable_viscosity) the step is NavierStokes::step(f, mu)'s: the
// explicit half of the viscous term with mu (the Laplacian that momentum_rhs added taken out again,
// operators.hpp's laplacian_levels), and the implicit half by the GMRES on slabs (viscosity.hpp).
// Restart state as in navier_stokes.hpp: flow().u, previous_advection(), has_previous_advection(),
// time(), steps().
#include <mpi.h>

#include <array>
#include <memory>
#include <optional>

#include "capsflow/fluid/base_flow.hpp"
#include "capsflow/fluid/grid.hpp"
#include "capsflow/fluid/slab.hpp"
#include "capsflow/fluid/slab_halo.hpp"
#include "capsflow/fluid/slab_stokes.hpp"
#include "capsflow/fluid/viscosity.hpp"

namespace capsflow::fluid {

class SlabNavierStokes {
 public:
  // As NavierStokes (re > 0, dt > 0, implicitness 1/2 or 1); starts from the laminar profile.
  SlabNavierStokes(const Grid& grid, double re, double dt, MPI_Comm comm, int threads, Planning planning,
                   double implicitness, BaseFlow base);

  // One step with the body force f (this rank's slab of it) at time() + dt/2.
  void step(const StaggeredVector& f);
  // Variable viscosity, as NavierStokes::enable_variable_viscosity: the slab GMRES with alpha =
  // Re/dt, beta = implicitness, preconditioner viscosity mu0 (again after set_time_step). Collective.
  void enable_variable_viscosity(double mu0, KrylovOptions options);
  // One step with the viscous term Div[mu (Grad u + Grad u^T)], as NavierStokes::step(f, mu); mu in
  // the layout of variable()->span(). Throws UnsupportedError if not enabled. Collective.
  KrylovReport step(const StaggeredVector& f, const ViscosityField& mu);
  const VariableViscositySolver* variable() const { return variable_.get(); }
  void set_time_step(double dt, double implicitness);
  void set_laminar();
  void set_rest();

  const Slab& slab() const { return stokes_.slab(); }
  SlabStokesSolver& stokes() { return stokes_; }
  FlowField& flow() { return flow_; }
  const FlowField& flow() const { return flow_; }
  StaggeredVector& previous_advection() { return adv_prev_; }
  const StaggeredVector& previous_advection() const { return adv_prev_; }
  bool has_previous_advection() const { return has_prev_; }
  void set_previous_advection_valid(bool v) { has_prev_ = v; }
  double time() const { return t_; }
  void set_time(double t) { t_ = t; }
  long steps() const { return steps_; }
  void set_steps(long n) { steps_ = n; }
  double dt() const { return dt_; }
  double implicitness() const { return beta_; }
  double communication_seconds() const {
    return stokes_.communication_seconds() + halo_seconds_ + (variable_ ? variable_->communication_seconds() : 0.0);
  }

 private:
  void build_rhs(const StaggeredVector& f);  // the halo and the explicit part: the rhs over adv_prev_
  void finish_step();

  Grid grid_;
  double re_, dt_, beta_;
  BaseFlow base_;
  SlabStokesSolver stokes_;
  FlowField flow_;
  StaggeredVector adv_, adv_prev_;  // N^n (being built), N^{n-1} (overwritten by the rhs in step)
  std::array<std::optional<SlabHalo>, 3> halo_;
  std::array<RealArray, 3> ghosted_;
  bool has_prev_ = false;
  double t_ = 0;
  long steps_ = 0;
  double halo_seconds_ = 0;
  std::unique_ptr<VariableViscositySolver> variable_;
  double variable_mu0_ = 1;
  KrylovOptions variable_options_{};
  StaggeredVector scratch_;  // with variable_: Lap u^n, then V_mu(u^n), on this rank's levels
  int threads_ = 1;  // (for the variable-viscosity solver it makes)
  MPI_Comm comm_ = MPI_COMM_NULL;
};

}  // namespace capsflow::fluid
