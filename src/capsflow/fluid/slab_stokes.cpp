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

void SlabStokesSolver::describe_exchanges() {
  // The components' blocks start 64-byte aligned in the spectra (component_stride_); v's lines
  // hold Ny + 1 levels, so the lines of w and p start one level later (line_offset_).
  auto levels = [&](int components) {
    return [&, components](int q) { return slab_levels_type(slab_, modes_, components, component_stride_, q); };
  };
  auto lines = [&](int components) {
    return [&, components](int q) { return slab_lines_type(grid_, slab_, components, line_offset_, q); };
  };
  to_modes_ = TypedExchange(slab_.ranks, levels(kForceComponents), lines(kForceComponents));
  to_levels_ = TypedExchange(slab_.ranks, lines(kSolutionComponents), levels(kSolutionComponents));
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

void SlabStokesSolver::all_to_all(const TypedExchange& e, const Complex* send, Complex* receive) {
  const double start = MPI_Wtime();
  e.run(send, receive, comm_, "MPI_Alltoallw (Stokes solve)");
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
// v is 0.
void SlabStokesSolver::exchange_top_face(StaggeredVector& u) {
  const double start = MPI_Wtime();
  fluid::exchange_top_face(grid_, slab_, comm_, u.y);
  comm_seconds_ += MPI_Wtime() - start;
}

}  // namespace capsflow::fluid
