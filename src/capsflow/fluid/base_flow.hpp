#pragma once
// The base flow: what drives the fluid between the walls when no capsule disturbs it.
//
// Two things drive a channel periodic in x and z: the walls y = -+Ly/2 sliding in x at u_bottom,
// u_top, and a uniform mean pressure gradient dp/dx = -G (G > 0 pushes the fluid towards +x). The
// steady laminar flow they give (viscosity 1, units of grid.hpp) is plane Couette-Poiseuille flow,
//     u0(y) = c + s y + (G/2) (Ly^2/4 - y^2),   c = (u_top + u_bottom)/2,  s = (u_top - u_bottom)/Ly.
// The solvers carry the walls as boundary values and the pressure gradient as a uniform body force
// G e_x (added to the immersed-boundary force), so a run with capsules feels exactly this drive.
//
// Nondimensionalisation (docs/fluid.md, "Base flows"): the unit of rate is the shear rate at the
// walls, so the capillary number Ca = mu gamma_w a / G_s keeps its meaning (G = Ca/3 in the config):
//   shear       walls at -+Ly/2, G = 0:             u0 = y, shear rate 1 everywhere.
//   poiseuille  walls at rest,   G = 2/Ly:          u0 = (Ly/4)(1 - (2y/Ly)^2), wall shear rate 1,
//               centre-line speed U_max = Ly/4, mean speed Ly/6.
//   couette_poiseuille: the wall speeds and G as given (their rate unit is the user's choice).
//
// On the MAC grid the discrete steady solution is known in closed form: the y-Laplacian of a
// parabola is exact, and the ghost value u_{-1} = 2 u_wall - u_0 of the wall condition (operators.hpp)
// is met by the parabola shifted by G hy^2/8 (docs/fluid.md derives it):
//     u0_h(y_j) = c + s y_j + (G/2) (Ly^2/4 + hy^2/4 - y_j^2)   at the centre levels y_j,
// which the Stokes and Navier-Stokes solvers reproduce to round-off (tests/fluid/base_flow_test.cpp).
#include <array>
#include <string>

#include "capsflow/fluid/grid.hpp"

namespace capsflow::fluid {

enum class BaseFlowKind { shear, poiseuille, couette_poiseuille };

struct BaseFlow {
  BaseFlowKind kind = BaseFlowKind::shear;
  double wall_mean = 0.0;   // c = (u_top + u_bottom)/2       [shear rate a]
  double wall_shear = 1.0;  // s = (u_top - u_bottom)/Ly      [shear rate]
  double drive = 0.0;       // G = -dp/dx, force per volume   [mu shear rate / a]

  // u = y: the walls at -+Ly/2 (the paper's flow; the default).
  static BaseFlow shear();
  // Walls at rest driven by G = 2/Ly, so that the wall shear rate is 1.
  static BaseFlow poiseuille(double ly);
  // Wall speeds and pressure gradient as given; throws ConfigError for non-finite values.
  static BaseFlow couette_poiseuille(double ly, double u_bottom, double u_top, double drive);

  double u_bottom(double ly) const { return wall_mean - 0.5 * wall_shear * ly; }
  double u_top(double ly) const { return wall_mean + 0.5 * wall_shear * ly; }
  // The part of the flow the sliding walls carry, c + s y (the solvers' perturbation is taken
  // about it: it meets the wall values and has zero Laplacian and zero advection residual).
  double walls(double y) const { return wall_mean + wall_shear * y; }
  // The continuum laminar profile u0(y), and the discrete one u0_h at a centre level of g.
  double laminar(double ly, double y) const;
  double laminar_on_grid(const Grid& g, double y) const;
  // Shear rate du0/dy of the continuum profile at the bottom and top wall.
  double wall_rate_bottom(double ly) const { return wall_shear + drive * 0.5 * ly; }
  double wall_rate_top(double ly) const { return wall_shear - drive * 0.5 * ly; }
  // The pressure gradient as the uniform body force (G, 0, 0) the solvers are given [mu shear rate / a].
  std::array<double, 3> drive_force() const { return {drive, 0.0, 0.0}; }
  // Largest |u0| across the channel (the advective speed of the time-step limits).
  double max_speed(double ly) const;
  // Flow rate per unit span of the discrete profile, sum_j hy u0_h(y_j) (the value fluid.csv reports).
  double laminar_flow_rate(const Grid& g) const;

  std::string describe(double ly) const;  // one line for the log
};

// u = u0_h(y) (the steady laminar profile on the grid), v = w = 0, p = 0.
void set_laminar(const Grid& g, const BaseFlow& base, FlowField& f);
// u = c + s y (the walls' part only), v = w = 0, p = 0: the field the solvers perturb.
void set_walls(const Grid& g, const BaseFlow& base, FlowField& f);
// f = drive_force() everywhere; the immersed-boundary force is spread on top of it (the coupled
// step sets it in the spreading's own region instead: ib::MarkerTransfer::locate_and_spread).
void set_drive(const BaseFlow& base, StaggeredVector& f);

}  // namespace capsflow::fluid
