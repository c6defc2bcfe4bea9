#pragma once
// The fluid's three face grids as the immersed boundary sees them (positions in fluid/grid.hpp).
// The y-faces skip the two wall levels, where v = 0 is imposed: a kernel that would touch them is
// a kernel reaching into a wall. Pointers into a StaggeredVector's y-component for these lattices
// start one plane (grid.plane()) in, past the bottom wall level.
#include "capsflow/fluid/grid.hpp"
#include "capsflow/ib/lattice.hpp"

namespace capsflow::sim {

void make_face_lattices(const fluid::Grid& g, ib::Lattice (&L)[3]);

}  // namespace capsflow::sim
