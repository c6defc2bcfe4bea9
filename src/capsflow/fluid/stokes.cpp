#include "capsflow/fluid/stokes.hpp"

#include <omp.h>

#include <algorithm>

#include "capsflow/core/error.hpp"

namespace capsflow::fluid {
StokesSolver::StokesSolver(const Grid& grid, StokesCoefficients c, int threads, Planning planning)
    : grid_(grid),
      threads_(std::max(1, threads)),
      modes_(static_cast<std::size_t>(grid.nx) * (grid.nz / 2 + 1)),
      modes_solver_(grid, c, 0, modes_),
      fft_centre_(grid.nx, grid.nz, grid.ny, threads_, planning),
      fft_yface_(grid.nx, grid.nz, grid.ny + 1, threads_, planning),
      su_(modes_ * grid.ny),
      sv_(modes_ * (grid.ny + 1)),
      sw_(modes_ * grid.ny),
      sp_(modes_ * grid.ny) {}

void StokesSolver::set_coefficients(StokesCoefficients c) { modes_solver_.set_coefficients(c); }

std::size_t StokesSolver::memory_bytes() const {
  return modes_solver_.memory_bytes() + modes_ * (4 * static_cast<std::size_t>(grid_.ny) + 1) * sizeof(Complex);
}

// One parallel region for the whole solve: each thread transforms its share of the levels, a
// barrier (the per-mode solves need every level of a mode), each thread its share of the modes, a
// barrier, each thread transforms its levels back. Three synchronisations instead of
// the eight regions of one threaded FFTW call per transform (fft.hpp says why that matters).
void StokesSolver::solve_perturbation(const StaggeredVector& f, StaggeredVector& u, RealArray& p) {
  solve_in_one_region(f, u, p, nullptr);
}

// With `walls`, each thread adds the walls' part c + s y to u on its own levels at the end (what
// solve() needs), so that no serial pass over u follows the region.
void StokesSolver::solve_in_one_region(const StaggeredVector& f, StaggeredVector& u, RealArray& p, const BaseFlow* walls) {
#pragma omp parallel num_threads(threads_) if (threads_ > 1)
  {
    const LevelShare share = levels_of_thread();
    forward_share(f, share);
#pragma omp barrier
    // Every thread the same number of modes (within one), in blocks of at most kModesPerBlock.
    const ItemRange modes = thread_share(static_cast<int>(modes_), omp_get_thread_num(), omp_get_num_threads());
    for (std::size_t m = modes.begin; m < static_cast<std::size_t>(modes.end); m += kModesPerBlock)
      modes_solver_.solve(su_.data(), sv_.data(), sw_.data(), sp_.data(), m, std::min<std::size_t>(modes.end, m + kModesPerBlock));
#pragma omp barrier
    inverse_share(u, p, share);
    if (walls != nullptr) add_walls(*walls, u, share.centres);
  }
}

// This thread's share of the centre levels and of the y-face levels (call inside the region).
StokesSolver::LevelShare StokesSolver::levels_of_thread() const {
  const int t = omp_get_thread_num(), T = omp_get_num_threads();
  return {thread_share(grid_.ny, t, T), thread_share(grid_.ny + 1, t, T)};
}

void StokesSolver::forward_share(const StaggeredVector& f, const LevelShare& share) {
  fft_centre_.forward_levels(f.x.data(), su_.data(), share.centres.begin, share.centres.end);
  fft_yface_.forward_levels(f.y.data(), sv_.data(), share.faces.begin, share.faces.end);
  fft_centre_.forward_levels(f.z.data(), sw_.data(), share.centres.begin, share.centres.end);
}

void StokesSolver::inverse_share(StaggeredVector& u, RealArray& p, const LevelShare& share) {
  fft_centre_.inverse_levels(su_.data(), u.x.data(), share.centres.begin, share.centres.end);
  fft_yface_.inverse_levels(sv_.data(), u.y.data(), share.faces.begin, share.faces.end);
  fft_centre_.inverse_levels(sw_.data(), u.z.data(), share.centres.begin, share.centres.end);
  fft_centre_.inverse_levels(sp_.data(), p.data(), share.centres.begin, share.centres.end);
}

void StokesSolver::add_walls(const BaseFlow& base, StaggeredVector& u, ItemRange levels) const {
  const std::size_t plane = grid_.plane();
  for (int j = levels.begin; j < levels.end; ++j) {
    const double y = base.walls(grid_.y(Location::x_face, j));
    double* ux = u.x.data() + grid_.index(j, 0, 0);
    for (std::size_t q = 0; q < plane; ++q) ux[q] += y;
  }
}

void StokesSolver::solve(const StaggeredVector& f, FlowField& out, const BaseFlow& base) {
  if (coefficients().alpha != 0.0) throw UnsupportedError("StokesSolver::solve with moving walls needs alpha = 0");
  solve_in_one_region(f, out.u, out.p, &base);
}

// The floor of solve_perturbation: its seven transforms in the same one-region arrangement, with
// the barrier where the solve has one. The pressure spectrum is a copy of the x one (each thread
// copies its own levels, about 3 % of the floor at 64^3): an inverse transform destroys its input,
// and repeating it on its own leftovers would let the values grow without bound.
void StokesSolver::transforms_only(const StaggeredVector& f, StaggeredVector& u, RealArray& p) {
  const std::size_t M = modes_;
#pragma omp parallel num_threads(threads_) if (threads_ > 1)
  {
    const LevelShare share = levels_of_thread();
    forward_share(f, share);
    std::copy(su_.data() + share.centres.begin * M, su_.data() + share.centres.end * M, sp_.data() + share.centres.begin * M);
#pragma omp barrier
    inverse_share(u, p, share);
  }
}

}  // namespace capsflow::fluid
