#pragma once
// Navier-Stokes time stepping for the wall-bounded channel, second order in time and space.
//
//   Re (du/dt + Div(u u)) = -Grad p + Lap u + f,   Div u = 0,   u = (u_wall, 0, 0) on y = +-Ly/2
// (units: shear rate 1, viscosity 1, density Re; time in 1/shear rate). The walls slide as the base
// flow says (base_flow.hpp); its pressure gradient is part of f (set_drive). One step t -> t + dt:
//   Re (u^{n+1} - u^n)/dt + Grad p^{n+1/2} - (Lap u^{n+1} + Lap u^n)/2 = f^{n+1/2} - Re (3/2 N^n - 1/2 N^{n-1})
//   Div u^{n+1} = 0,   N = Div(u u) of the total velocity (base flow terms included).
// Crank-Nicolson viscous terms, Adams-Bashforth 2 advection (first step: N^{-1} = N^0).
// Or, with implicitness beta = 1 instead of 1/2, backward-Euler viscous terms (first order in time,
// L-stable): Re (u^{n+1} - u^n)/dt + Grad p^{n+1} - Lap u^{n+1} = f - Re (3/2 N^n - 1/2 N^{n-1}).
// Crank-Nicolson multiplies a grid-scale mode by (1 - r)/(1 + r), r = dt k^2 / (2 Re), which tends to
// -1 once dt >> Re h^2: such modes ring instead of decaying, and coupled to explicit immersed-boundary
// forces they grow (measured: a capsule at Re = 0.01 blew up at dt / (Re h^2) = 48, one at Re = 0.001
// at 200, while 32 ran; docs/coupling.md). Backward Euler damps them and tends to the Stokes solve. The
// velocity-pressure system of each step is solved *coupled and exactly* by the per-mode Stokes
// solver (alpha = Re/dt, beta = 1/2) for the perturbation u - (c + s y, 0, 0) about the walls' linear
// profile (base_flow.hpp): there is no splitting, so no
// projection boundary error at all; the pressure returned is p^{n+1/2}, and no previous pressure is
// needed to continue. Everything is allocated in the constructor; step() allocates nothing.
//
// With variable viscosity the same step is solved by preconditioned GMRES (viscosity.hpp).
//
// Restart state (bit-for-bit): flow().u (velocity at time()), previous_advection() (N^{n-1}, valid
// when has_previous_advection()), time(), steps(), dt. flow().p is output, not state.
#include <memory>

#include "capsflow/fluid/base_flow.hpp"
#include "capsflow/fluid/grid.hpp"
#include "capsflow/fluid/stokes.hpp"
#include "capsflow/fluid/viscosity.hpp"

namespace capsflow::fluid {

enum class ViscousScheme { automatic, crank_nicolson, backward_euler };
// The implicitness of the viscous terms: 1/2 for Crank-Nicolson, 1 for backward Euler; automatic:
// Crank-Nicolson while dt <= Re h^2 (h the smallest grid spacing: the step resolves a grid cell's
// viscous relaxation), backward Euler beyond, where the flow is quasi-steady on the scale of a step.
double viscous_implicitness(ViscousScheme scheme, double re, double dt, double h);

// The implicit part of a step as a Stokes problem: alpha = Re/dt, beta = the implicitness.
// ConfigError for Re <= 0, dt <= 0 or an implicitness other than 1/2 and 1.
StokesCoefficients implicit_part(double re, double dt, double implicitness);

class NavierStokes {
 public:
  // re > 0, dt > 0. Starts from the base flow's steady laminar profile at t = 0.
  // implicitness: 1/2 Crank-Nicolson, 1 backward Euler (viscous_implicitness below).
  NavierStokes(const Grid& grid, double re, double dt, int threads = 1, Planning planning = Planning::measure,
               double implicitness = 0.5, BaseFlow base = BaseFlow::shear());

  // One step with the body force f (force per volume) evaluated at time() + dt/2.
  void step(const StaggeredVector& f);

  // Variable viscosity (inner fluid of viscosity ratio lambda): call once at setup; allocates the
  // Krylov solver of viscosity.hpp with alpha = Re/dt, beta = 1/2 and preconditioner viscosity mu0.
  void enable_variable_viscosity(double mu0, KrylovOptions options);
  // One step with viscous term Div[mu (Grad u + Grad u^T)], Crank-Nicolson with the same mu (the
  // caller's mu at time() + dt/2) in both halves. Throws UnsupportedError if not enabled,
  // NumericalError if GMRES does not converge.
  KrylovReport step(const StaggeredVector& f, const ViscosityField& mu);

  // Continue with steps of another length dt (and implicitness): the implicit part is factorised
  // again (and the variable-viscosity solver rebuilt). State, time and the advection history are
  // kept; the caller decides whether N^{n-1}, computed one old step back, may still enter the
  // Adams-Bashforth extrapolation (set_previous_advection_valid). Allocates; for rare changes
  // (sim::Simulation's sub-steps after an instability), not for every step.
  void set_time_step(double dt, double implicitness);

  // Initial conditions (also reset time, step count and advection history).
  void set_laminar();  // u = u0_h(y), the base flow's steady profile on the grid
  void set_rest();     // u = 0 inside, walls moving and pressure gradient on (impulsive start)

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
  double reynolds() const { return re_; }
  double implicitness() const { return beta_; }
  const Grid& grid() const { return grid_; }
  const BaseFlow& base() const { return base_; }
  StokesSolver& stokes() { return stokes_; }

 private:
  void build_rhs(const StaggeredVector& f);
  void finish_step();

  Grid grid_;
  double re_, dt_, beta_;
  BaseFlow base_;
  StokesSolver stokes_;
  FlowField flow_;
  StaggeredVector adv_, adv_prev_;  // N^n (being built), N^{n-1} (overwritten by the rhs in step)
  std::unique_ptr<VariableViscositySolver> variable_;
  double variable_mu0_ = 1;          // enable_variable_viscosity's arguments, to rebuild it
  KrylovOptions variable_options_{};  // for another step (set_time_step)
  StaggeredVector scratch_;  // allocated with variable_
  bool has_prev_ = false;
  double t_ = 0;
  long steps_ = 0;
};

}  // namespace capsflow::fluid
