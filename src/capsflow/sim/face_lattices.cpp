#include "capsflow/sim/face_lattices.hpp"

namespace capsflow::sim {

void make_face_lattices(const fluid::Grid& g, ib::Lattice (&L)[3]) {
  const ib::Axis x_face{g.nx, -g.lx / 2, g.hx, true}, x_mid{g.nx, -g.lx / 2 + g.hx / 2, g.hx, true};
  const ib::Axis z_face{g.nz, -g.lz / 2, g.hz, true}, z_mid{g.nz, -g.lz / 2 + g.hz / 2, g.hz, true};
  const ib::Axis y_mid{g.ny, -g.ly / 2 + g.hy / 2, g.hy, false}, y_inner{g.ny - 1, -g.ly / 2 + g.hy, g.hy, false};
  L[0] = {x_face, y_mid, z_mid};
  L[1] = {x_mid, y_inner, z_mid};
  L[2] = {x_mid, y_mid, z_face};
}

}  // namespace capsflow::sim
