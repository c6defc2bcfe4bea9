#include "capsflow/fluid/slab_stokes.hpp"

#include <omp.h>

#include <algorithm>
#include <string>

#include "capsflow/core/error.hpp"
#include "capsflow/core/mpi_session.hpp"
#include "capsflow/core/thread_share.hpp"

namespace capsflow::fluid {
namespace {

constexpr int kForceComponents = 3;     // f_x, f_y, f_z
constexpr int kSolutionComponents = 4;  // u', v', w', p
constexpr int kHaloTag = 16;

}  // namespace

SlabStokesSolver::SlabStokesSolver(const Grid& grid, StokesCoefficients c, MPI_Comm comm, int threads, Planning planning)
    : grid_(grid),
      comm_(comm),
      slab_(Slab::of(grid, comm)),
      threads_(std::max(1, threads)),
      modes_(static_cast<std::size_t>(grid.nx) * (grid.nz / 2 + 1)),
      modes_solver_(grid, c, slab_.m0, slab_.nm),
      fft_(grid.nx, grid.nz, slab_.nj, threads_, planning),
      component_stride_((modes_ * slab_.nj + 3) / 4 * 4),
      spectra_(4 * component_stride_),
      lines_(slab_.nm * (4 * static_cast<std::size_t>(grid.ny) + 1)) {
  const std::size_t ny = grid.ny, nm = slab_.nm;
  line_offset_[0] = 0;
  line_offset_[1] = ny * nm;
  line_offset_[2] = (2 * ny + 1) * nm;
  line_offset_[3] = (3 * ny + 1) * nm;
  describe_exchanges();
}

SlabStokesSolver::~SlabStokesSolver() {
  if (!mpi_active()) return;
  for (Exchange* e : {&to_modes_, &to_levels_})
    for (int q = 0; q < slab_.ranks; ++q) {
      if (e->send_count[q] != 0) MPI_Type_free(&e->send_type[q]);
      if (e->receive_count[q] != 0) MPI_Type_free(&e->receive_type[q]);
    }
}

// Rows (component, level) of this rank's spectra, the stretch of rank q's modes in each: per
// component a vector of equal blocks at the stride of a level, the components at their (64-byte
// aligned) offsets, all displaced to q's first mode. Null when empty.
MPI_Datatype SlabStokesSolver::levels_type(int components, int q) const {
  const ItemRange modes = slab_.modes_of(modes_, q);
  const int nm_q = modes.end - modes.begin;
  if (slab_.nj == 0 || nm_q == 0) return MPI_DATATYPE_NULL;
  const auto complex_bytes = static_cast<MPI_Aint>(sizeof(Complex));
  MPI_Datatype rows = MPI_DATATYPE_NULL, placed = MPI_DATATYPE_NULL;
  mpi_check(MPI_Type_create_hvector(slab_.nj, 2 * nm_q, static_cast<MPI_Aint>(modes_) * complex_bytes, MPI_DOUBLE, &rows),
            "MPI_Type_create_hvector (Stokes: levels)");
  std::vector<int> one(components, 1);
  std::vector<MPI_Aint> at(components);
  for (int c = 0; c < components; ++c)
    at[c] = (static_cast<MPI_Aint>(c) * static_cast<MPI_Aint>(component_stride_) + modes.begin) * complex_bytes;
  mpi_check(MPI_Type_create_hindexed(components, one.data(), at.data(), rows, &placed),
            "MPI_Type_create_hindexed (Stokes: levels)");
  MPI_Type_free(&rows);
  mpi_check(MPI_Type_commit(&placed), "MPI_Type_commit");
  return placed;
}

// The levels of rank q in each component's y-lines of this rank's modes: one contiguous block of
// q's levels x this rank's modes per component. Null when empty.
MPI_Datatype SlabStokesSolver::lines_type(int components, int q) const {
  const ItemRange levels = slab_.levels_of(grid_, q);
  const int nj_q = levels.end - levels.begin;
  if (slab_.nm == 0 || nj_q == 0) return MPI_DATATYPE_NULL;
  std::vector<int> length(components, 2 * nj_q * static_cast<int>(slab_.nm));
  std::vector<MPI_Aint> at(components);
  for (int c = 0; c < components; ++c)
    at[c] = static_cast<MPI_Aint>((line_offset_[c] + levels.begin * slab_.nm) * sizeof(Complex));
  MPI_Datatype t = MPI_DATATYPE_NULL;
  mpi_check(MPI_Type_create_hindexed(components, length.data(), at.data(), MPI_DOUBLE, &t),
            "MPI_Type_create_hindexed (Stokes: lines)");
  mpi_check(MPI_Type_commit(&t), "MPI_Type_commit");
  return t;
}

// A rank with nothing for q sends it no element (count 0; MPI_DOUBLE stands in for the type).
void SlabStokesSolver::describe_exchanges() {
  const int P = slab_.ranks;
  auto fill = [P](Exchange& e, auto&& send, auto&& receive) {
    e.zero.assign(P, 0);
    e.send_count.assign(P, 0);
    e.receive_count.assign(P, 0);
    e.send_type.assign(P, MPI_DOUBLE);
    e.receive_type.assign(P, MPI_DOUBLE);
    for (int q = 0; q < P; ++q) {
      if (MPI_Datatype s = send(q); s != MPI_DATATYPE_NULL) {
        e.send_type[q] = s;
        e.send_count[q] = 1;
      }
      if (MPI_Datatype r = receive(q); r != MPI_DATATYPE_NULL) {
        e.receive_type[q] = r;
        e.receive_count[q] = 1;
      }
    }
  };
  fill(to_modes_, [&](int q) { return levels_type(kForceComponents, q); },
       [&](int q) { return lines_type(kForceComponents, q); });
  fill(to_levels_, [&](int q) { return lines_type(kSolutionComponents, q); },
       [&](int q) { return levels_type(kSolutionComponents, q); });
}

std::size_t SlabStokesSolver::memory_bytes() const {
  return modes_solver_.memory_bytes() + (spectra_.size() + lines_.size()) * sizeof(Complex);
}

void SlabStokesSolver::solve_perturbation(const StaggeredVector& f, StaggeredVector& u, RealArray& p) {
  solve_in_one_region(f, u, p, nullptr);
}

void SlabStokesSolver::solve(const StaggeredVector& f, FlowField& out, const BaseFlow& base) {
  if (coefficients().alpha != 0.0) throw UnsupportedError("SlabStokesSolver::solve with moving walls needs alpha = 0");
  solve_in_one_region(f, out.u, out.p, &base);
}

void SlabStokesSolver::all_to_all(const Exchange& e, const Complex* send, Complex* receive) {
  const double start = MPI_Wtime();
  mpi_check(MPI_Alltoallw(send, e.send_count.data(), e.zero.data(), e.send_type.data(), receive, e.receive_count.data(),
                          e.zero.data(), e.receive_type.data(), comm_),
            "MPI_Alltoallw (Stokes solve)");
  comm_seconds_ += MPI_Wtime() - start;
}

void SlabStokesSolver::solve_in_one_region(const StaggeredVector& f, StaggeredVector& u, RealArray& p, const BaseFlow* walls) {
  // Each component's block starts 64-byte aligned (component_stride_ a multiple of 4 complex
  // numbers): the one-level plans were made for levels at offsets from an aligned array (fft.hpp).
  Complex* sx = spectra_.data();
  Complex* sy = sx + component_stride_;
  Complex* sz = sy + component_stride_;
  Complex* sp = sz + component_stride_;
#pragma omp parallel num_threads(threads_) if (threads_ > 1)
  {
    const int t = omp_get_thread_num(), T = omp_get_num_threads();
    // 1. This thread's levels transformed.
    const ItemRange levels = thread_share(slab_.nj, t, T);
    fft_.forward_levels(f.x.data(), sx, levels.begin, levels.end);
    fft_.forward_levels(f.y.data(), sy, levels.begin, levels.end);
    fft_.forward_levels(f.z.data(), sz, levels.begin, levels.end);
#pragma omp barrier
    // 2. Levels -> the y-lines of this rank's modes, over all ranks.
#pragma omp master
    all_to_all(to_modes_, spectra_.data(), lines_.data());
#pragma omp barrier
    // 3. The solves of this thread's share of the modes.
    const ItemRange modes = thread_share(static_cast<int>(slab_.nm), t, T);
    for (std::size_t m = modes.begin; m < static_cast<std::size_t>(modes.end); m += kModesPerBlock)
      modes_solver_.solve(line(0), line(1), line(2), line(3), m, std::min<std::size_t>(modes.end, m + kModesPerBlock));
#pragma omp barrier
    // 4. Back to the levels (v's top wall level j = Ny is not sent: a slab's top face comes from
    // step 5), and this thread's levels transformed back.
#pragma omp master
    all_to_all(to_levels_, lines_.data(), spectra_.data());
#pragma omp barrier
    fft_.inverse_levels(sx, u.x.data(), levels.begin, levels.end);
    fft_.inverse_levels(sy, u.y.data(), levels.begin, levels.end);
    fft_.inverse_levels(sz, u.z.data(), levels.begin, levels.end);
    fft_.inverse_levels(sp, p.data(), levels.begin, levels.end);
    if (walls != nullptr)
      for (int l = levels.begin; l < levels.end; ++l) {
        const double y = walls->walls(grid_.y(Location::x_face, slab_.j0 + l));
        double* ux = u.x.data() + static_cast<std::size_t>(l) * grid_.plane();
        for (std::size_t q = 0; q < grid_.plane(); ++q) ux[q] += y;
      }
  }
  exchange_top_face(u);
}

// 5. The y-face above a slab's top cell is the first face of the next rank's slab; the top wall's
// v is 0. Each rank sends its first face down and receives its top face from above.
void SlabStokesSolver::exchange_top_face(StaggeredVector& u) {
  const std::size_t plane = grid_.plane();
  const bool holds = slab_.nj > 0;
  const bool top_is_wall = slab_.holds_top_wall(grid_);
  const int below = holds && slab_.rank > 0 ? slab_.rank - 1 : MPI_PROC_NULL;
  const int above = holds && !top_is_wall ? slab_.rank + 1 : MPI_PROC_NULL;
  double* first = holds ? u.y.data() : nullptr;
  double* top = holds ? u.y.data() + static_cast<std::size_t>(slab_.nj) * plane : nullptr;
  const int count = static_cast<int>(plane);
  const double start = MPI_Wtime();
  mpi_check(MPI_Sendrecv(first, below == MPI_PROC_NULL ? 0 : count, MPI_DOUBLE, below, kHaloTag, top,
                         above == MPI_PROC_NULL ? 0 : count, MPI_DOUBLE, above, kHaloTag, comm_, MPI_STATUS_IGNORE),
            "MPI_Sendrecv (Stokes: top y-face)");
  comm_seconds_ += MPI_Wtime() - start;
  if (holds && top_is_wall) std::fill(top, top + plane, 0.0);
}

}  // namespace capsflow::fluid
