#pragma once
// The fluid cut into slabs of whole y-levels, one slab per MPI rank (issue #16's design).
//
// In real space a rank holds the cell levels [j0, j0 + nj) of every field: the centres and the x-
// and z-faces of those cells, and the y-faces j0 .. j0 + nj (the face below each of its cells and
// the one above its top cell, which is the next rank's first face, or the top wall). So a slab's
// field has the layout of a whole field (grid.hpp) with Ny replaced by nj, and nj + 1 y-face levels.
// In spectral space, after the transpose, a rank holds the whole y-lines of the Fourier modes
// [m0, m0 + nm) of the x-z half spectrum (mode = ix*(Nz/2+1) + kz), which is what the per-mode
// solves need (mode_solver.hpp).
//
// The blocks are ceil(Ny/P) levels and ceil(modes/P) modes per rank, in rank order (FFTW-MPI's
// default blocks); the last ranks can hold fewer, or none (18 levels on 7 ranks leaves rank 6
// empty). Such a rank holds no levels but still joins every collective call.
#include <mpi.h>

#include <cstddef>
#include <vector>

#include "capsflow/core/thread_share.hpp"
#include "capsflow/fluid/base_flow.hpp"
#include "capsflow/fluid/grid.hpp"

namespace capsflow::fluid {

struct Slab {
  int ranks = 1, rank = 0;
  int j0 = 0, nj = 0;          // cell levels of this rank
  std::size_t m0 = 0, nm = 0;  // Fourier modes of this rank after the transpose
  int level_block = 0;         // levels per rank (the last ranks may hold fewer)
  std::size_t mode_block = 0;  // modes per rank (likewise)

  // The slab of this rank of `comm`. Throws ConfigError as check_split does. Collective.
  static Slab of(const Grid& grid, MPI_Comm comm);
  // ConfigError, naming the sizes, when a grid of ny cells in y and `modes` x-z modes cannot be
  // split over `ranks`: fewer cells in y, or fewer modes, than ranks.
  static void check_split(int ny, std::size_t modes, int ranks);

  // Levels of a slab field at location l: nj, and nj + 1 for y-faces (none on an empty rank).
  int levels(Location l) const { return l == Location::y_face && nj > 0 ? nj + 1 : nj; }
  std::size_t size(const Grid& g, Location l) const { return g.plane() * static_cast<std::size_t>(levels(l)); }
  // The cell levels and the modes of rank q (any rank of the communicator).
  ItemRange levels_of(const Grid& g, int q) const;
  ItemRange modes_of(std::size_t modes, int q) const;

  // True when this rank's top y-face is the top wall (or it holds no levels).
  bool holds_top_wall(const Grid& g) const { return j0 + nj == g.ny; }
};

// The whole grid's sizes and spacings with Ny replaced by the slab's nj: for stencils run over a
// slab's own levels with the whole grid's arithmetic (the divergence of a slab field, whose nj + 1
// y-faces the slab holds). Its positions y() are not the slab's: use the whole grid for those.
Grid slab_levels_grid(const Grid& g, const Slab& s);

// Fields of the slab, zero.
StaggeredVector slab_vector(const Grid& g, const Slab& s);
FlowField slab_flow(const Grid& g, const Slab& s);

// The slab's levels of a whole field, and a whole field's levels from a slab (for tests, and for
// gathering an output on one rank).
void copy_slab_from_whole(const Grid& g, const Slab& s, Location l, const RealArray& whole, RealArray& part);
void copy_slab_to_whole(const Grid& g, const Slab& s, Location l, const RealArray& part, RealArray& whole);

// The base flow's laminar profile on this rank's levels, as fluid::set_laminar on the whole grid
// (u = u0_h(y), v = w = p = 0).
void set_laminar(const Grid& g, const Slab& s, const BaseFlow& base, FlowField& f);

// The y-face above this rank's top cell (the last level of a y-face slab field) from the next rank,
// whose first face it is; 0 at the top wall. Collective (MPI_Sendrecv with the neighbours).
void exchange_top_face(const Grid& g, const Slab& s, MPI_Comm comm, RealArray& y_faces);

// Rank `root` gets in `whole` (resized) the whole field of which the ranks pass their slab parts:
// each rank's own levels, its cells', and for y-faces the top wall's with the rank whose cells reach
// it. The other ranks' `whole` is emptied. Collective (MPI_Gatherv).
void gather_whole(const Grid& g, const Slab& s, MPI_Comm comm, Location l, const RealArray& part,
                  std::vector<double>& whole, int root = 0);

}  // namespace capsflow::fluid
