#pragma once
// A channel held at a fixed flow rate: after each solve, the uniform pressure gradient is changed
// by the amount that brings the flow rate per unit span back to its target, exactly.
//
// Why it is exact: the solvers are linear in the body force, and a uniform x-force dG changes the
// solution by dG r(y) e_x, where r is the response of the mean (kx = kz = 0) mode to a unit force,
//     (alpha - beta D_yy) r = 1 at the centre levels, r = 0 on the walls (ghost r_{-1} = -r_0),
// the same tridiagonal system the per-mode solver factorises (stokes.hpp; alpha = 0, beta = 1 for
// Stokes, whose r is the unit parabola of base_flow.hpp; alpha = Re/dt and the implicitness for a
// Navier-Stokes step). Adding dG r to u with dG = (Q_target - Q(u)) / Q(r) is the solve with the
// gradient G + dG, and Q(u + dG r) = Q_target to round-off. The pressure gradient G + dG is kept for
// the next step, so the corrections stay small.
//
// Constant viscosity only: with lambda != 1 the response to a uniform force is not r (it would need
// a second Krylov solve per step), and the configuration refuses that case.
// Units: flow rate per unit span [shear rate a^2], pressure gradient [mu shear rate / a].
#include <vector>

#include "capsflow/fluid/grid.hpp"

namespace capsflow::fluid {

class FlowRateControl {
 public:
  // alpha >= 0, beta > 0: the coefficients of the solver whose output is corrected.
  FlowRateControl(const Grid& grid, double alpha, double beta);
  // Another step length: r is computed again (no allocation).
  void set_coefficients(double alpha, double beta);

  // Adds dG r to u.x so that flow_rate(u) = target; returns dG.
  double correct(StaggeredVector& u, double target) const;
  // The two halves of correct(), for a flow held in slabs (slab_diagnostics.hpp): dG from the flow
  // rate now, and dG r added to the levels [first, first + levels) that `ux` (the x-velocity of
  // those levels, in the whole field's layout) holds.
  double drive_change(double flow_rate_now, double target) const { return (target - flow_rate_now) / q_r_; }
  void add_response(RealArray& ux, int first, int levels, double dG) const;

  const std::vector<double>& response() const { return r_; }  // r at the centre levels
  double response_flow_rate() const { return q_r_; }          // Q(r) = sum_j hy r_j

 private:
  Grid grid_;
  std::vector<double> r_, c_;  // the response; the sweep's scratch (sized once)
  double q_r_ = 0;
};

}  // namespace capsflow::fluid
