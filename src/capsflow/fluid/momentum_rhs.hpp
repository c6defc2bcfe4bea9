#pragma once
// The explicit part of a Navier-Stokes step (navier_stokes.hpp), on a range of y-levels of fields
// that may hold only some levels (MPI slabs, slab_navier_stokes.hpp): one fused pass per component
// that computes N^n = Div(u u), Lap u and
//   rhs = (Re/dt) u' + (1 - beta) Lap u' - Re (c1 N^n - c0 N^{n-1}) + f      (AB2: c1 = 3/2, c0 = 1/2),
// the rhs written over N^{n-1}. Level j reads the velocity at levels j - 1 .. j + 1, so a slab needs
// one halo level on each side. The same arithmetic on the whole grid and on a slab: bitwise equal.
#include <array>

#include "capsflow/fluid/base_flow.hpp"
#include "capsflow/fluid/grid.hpp"

namespace capsflow::fluid {

struct MomentumRhs {
  double re = 1, dt = 1, implicitness = 0.5;
  bool has_previous = false;  // N^{n-1} is valid (else the first step: N^n alone)
  BaseFlow base = BaseFlow::shear();
  std::array<const double*, 3> velocity{};  // u, v, w; row r is the whole field's level velocity_first + r
  int velocity_first = 0;
  std::array<const double*, 3> force{};     // f; row r is level out_first + r, as the outputs
  std::array<double*, 3> advection{};       // N^n, written
  std::array<double*, 3> rhs{};             // N^{n-1} read, the rhs written over it
  int out_first = 0;
  int first_level = 0, last_level = 0;      // the y-levels [first_level, last_level] computed (last may be Ny: the top wall's y-face)
  int threads = 1;
};

void momentum_rhs(const Grid& g, const MomentumRhs& m);

}  // namespace capsflow::fluid
