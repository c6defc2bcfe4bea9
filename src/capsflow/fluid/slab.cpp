#include "capsflow/fluid/slab.hpp"

#include <algorithm>
#include <string>

#include "capsflow/core/error.hpp"
#include "capsflow/core/mpi_session.hpp"

namespace capsflow::fluid {

void Slab::check_split(int ny, std::size_t modes, int ranks) {
  if (ny < ranks)
    throw ConfigError("the fluid cannot be split into " + std::to_string(ranks) + " slabs of y-levels: the grid has " +
                      std::to_string(ny) + " cells in y (grid.cells[1]); run on at most " + std::to_string(ny) +
                      " ranks, or give it more cells in y");
  if (modes < static_cast<std::size_t>(ranks))
    throw ConfigError("the fluid's " + std::to_string(modes) + " x-z Fourier modes cannot be shared by " +
                      std::to_string(ranks) + " ranks");
}

Slab Slab::of(const Grid& grid, MPI_Comm comm) {
  Slab s;
  s.ranks = mpi_size(comm);
  s.rank = mpi_rank(comm);
  const std::size_t modes = static_cast<std::size_t>(grid.nx) * (grid.nz / 2 + 1);
  check_split(grid.ny, modes, s.ranks);
  s.level_block = (grid.ny + s.ranks - 1) / s.ranks;
  s.mode_block = (modes + s.ranks - 1) / s.ranks;
  const ItemRange levels = s.levels_of(grid, s.rank);
  const ItemRange own_modes = s.modes_of(modes, s.rank);
  s.j0 = levels.begin;
  s.nj = levels.end - levels.begin;
  s.m0 = static_cast<std::size_t>(own_modes.begin);
  s.nm = static_cast<std::size_t>(own_modes.end - own_modes.begin);
  return s;
}

namespace {

ItemRange block_of(long n, long block, int q) {
  const long begin = std::min(n, q * block);
  return {static_cast<int>(begin), static_cast<int>(std::min(n, begin + block))};
}

}  // namespace

ItemRange Slab::levels_of(const Grid& g, int q) const { return block_of(g.ny, level_block, q); }

ItemRange Slab::modes_of(std::size_t modes, int q) const {
  return block_of(static_cast<long>(modes), static_cast<long>(mode_block), q);
}

Grid slab_levels_grid(const Grid& g, const Slab& s) {
  Grid local = g;  // hy stays Ly/Ny: not recomputed from a slab's length
  local.ny = s.nj;
  return local;
}

StaggeredVector slab_vector(const Grid& g, const Slab& s) {
  StaggeredVector v;
  v.x.assign(s.size(g, Location::x_face), 0.0);
  v.y.assign(s.size(g, Location::y_face), 0.0);
  v.z.assign(s.size(g, Location::z_face), 0.0);
  return v;
}

FlowField slab_flow(const Grid& g, const Slab& s) {
  FlowField f;
  f.u = slab_vector(g, s);
  f.p.assign(s.size(g, Location::centre), 0.0);
  return f;
}

void set_laminar(const Grid& g, const Slab& s, const BaseFlow& base, FlowField& f) {
  for (int l = 0; l < s.nj; ++l)
    std::fill_n(f.u.x.begin() + static_cast<std::ptrdiff_t>(l * g.plane()), g.plane(),
                base.laminar_on_grid(g, g.y(Location::x_face, s.j0 + l)));
  std::fill(f.u.y.begin(), f.u.y.end(), 0.0);
  std::fill(f.u.z.begin(), f.u.z.end(), 0.0);
  std::fill(f.p.begin(), f.p.end(), 0.0);
}

void copy_slab_from_whole(const Grid& g, const Slab& s, Location l, const RealArray& whole, RealArray& part) {
  const std::size_t first = g.plane() * static_cast<std::size_t>(s.j0);
  part.resize(s.size(g, l));
  std::copy(whole.begin() + static_cast<std::ptrdiff_t>(first),
            whole.begin() + static_cast<std::ptrdiff_t>(first + part.size()), part.begin());
}

void copy_slab_to_whole(const Grid& g, const Slab& s, Location l, const RealArray& part, RealArray& whole) {
  const std::size_t first = g.plane() * static_cast<std::size_t>(s.j0);
  std::copy(part.begin(), part.begin() + static_cast<std::ptrdiff_t>(s.size(g, l)),
            whole.begin() + static_cast<std::ptrdiff_t>(first));
}

void gather_whole(const Grid& g, const Slab& s, MPI_Comm comm, Location l, const RealArray& part,
                  std::vector<double>& whole, int root) {
  // Counted in planes, so that a whole field beyond 2^31 values does not overflow MPI's int counts.
  MPI_Datatype plane = MPI_DATATYPE_NULL;
  mpi_check(MPI_Type_contiguous(static_cast<int>(g.plane()), MPI_DOUBLE, &plane), "MPI_Type_contiguous (plane)");
  mpi_check(MPI_Type_commit(&plane), "MPI_Type_commit (plane)");
  const int top_face = l == Location::y_face && s.nj > 0 && s.holds_top_wall(g) ? 1 : 0;
  const int count = s.nj + top_face;
  std::vector<int> counts(static_cast<std::size_t>(s.ranks)), offsets(static_cast<std::size_t>(s.ranks), 0);
  mpi_check(MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, root, comm), "MPI_Gather (slab field)");
  if (s.rank == root) {
    for (int q = 1; q < s.ranks; ++q) offsets[q] = offsets[q - 1] + counts[q - 1];
    whole.resize(g.size(l));
  } else {
    whole.clear();
  }
  const int rc = MPI_Gatherv(part.data(), count, plane, whole.data(), counts.data(), offsets.data(), plane, root, comm);
  MPI_Type_free(&plane);
  mpi_check(rc, "MPI_Gatherv (slab field)");
}

void exchange_top_face(const Grid& g, const Slab& s, MPI_Comm comm, RealArray& y_faces) {
  // Each rank sends its first face down and receives its top face from above.
  constexpr int kTopFaceTag = 16;
  const std::size_t plane = g.plane();
  const bool holds = s.nj > 0;
  const bool top_is_wall = s.holds_top_wall(g);
  const int below = holds && s.rank > 0 ? s.rank - 1 : MPI_PROC_NULL;
  const int above = holds && !top_is_wall ? s.rank + 1 : MPI_PROC_NULL;
  double* first = holds ? y_faces.data() : nullptr;
  double* top = holds ? y_faces.data() + static_cast<std::size_t>(s.nj) * plane : nullptr;
  const int count = static_cast<int>(plane);
  mpi_check(MPI_Sendrecv(first, below == MPI_PROC_NULL ? 0 : count, MPI_DOUBLE, below, kTopFaceTag, top,
                         above == MPI_PROC_NULL ? 0 : count, MPI_DOUBLE, above, kTopFaceTag, comm, MPI_STATUS_IGNORE),
            "MPI_Sendrecv (top y-face)");
  if (holds && top_is_wall) std::fill(top, top + plane, 0.0);
}

}  // namespace capsflow::fluid
