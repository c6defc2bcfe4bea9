#include "capsflow/fluid/slab_poisson.hpp"

#include <omp.h>

#include <algorithm>

#include "capsflow/core/mpi_session.hpp"
#include "capsflow/core/thread_share.hpp"
#include "capsflow/fluid/mode_solver.hpp"
#include "capsflow/fluid/poisson.hpp"

namespace capsflow::fluid {

SlabNeumannPoisson::SlabNeumannPoisson(const Grid& grid, MPI_Comm comm, int threads, Planning planning)
    : grid_(grid),
      comm_(comm),
      slab_(Slab::of(grid, comm)),
      threads_(std::max(1, threads)),
      modes_(static_cast<std::size_t>(grid.nx) * (grid.nz / 2 + 1)),
      fft_(grid.nx, grid.nz, slab_.nj, threads_, planning),
      spectra_(modes_ * static_cast<std::size_t>(slab_.nj)),
      lines_(slab_.nm * static_cast<std::size_t>(grid.ny)),
      a_(neumann_systems(grid, slab_.m0, slab_.nm)),
      mean_rhs_(static_cast<std::size_t>(grid.ny)) {
  const std::size_t at_start[1] = {0};
  auto levels = [&](int q) { return slab_levels_type(slab_, modes_, 1, 0, q); };
  auto lines = [&](int q) { return slab_lines_type(grid_, slab_, 1, at_start, q); };
  to_modes_ = TypedExchange(slab_.ranks, levels, lines);
  to_levels_ = TypedExchange(slab_.ranks, lines, levels);
}

void SlabNeumannPoisson::solve(const RealArray& rhs, RealArray& phi) {
  // (k2 - D_yy) phi = -r, and 1/(Nx Nz) for the unnormalised transform pair (poisson.cpp).
  const double s = -1.0 / (static_cast<double>(grid_.nx) * grid_.nz);
  const bool mean_here = slab_.m0 == 0 && slab_.nm > 0;
#pragma omp parallel num_threads(threads_) if (threads_ > 1)
  {
    const int t = omp_get_thread_num(), T = omp_get_num_threads();
    const ItemRange levels = thread_share(slab_.nj, t, T);
    fft_.forward_levels(rhs.data(), spectra_.data(), levels.begin, levels.end);
    for (std::size_t q = static_cast<std::size_t>(levels.begin) * modes_; q < static_cast<std::size_t>(levels.end) * modes_; ++q)
      spectra_[q] *= s;
#pragma omp barrier
#pragma omp master
    {
      const double start = MPI_Wtime();
      to_modes_.run(spectra_.data(), lines_.data(), comm_, "MPI_Alltoallw (Poisson solve)");
      comm_seconds_ += MPI_Wtime() - start;
      if (mean_here)
        for (int r = 0; r < grid_.ny; ++r) mean_rhs_[r] = -lines_[r * slab_.nm].real();  // plane mean of r
    }
#pragma omp barrier
    const ItemRange modes = thread_share(static_cast<int>(slab_.nm), t, T);
    for (std::size_t m = modes.begin; m < static_cast<std::size_t>(modes.end); m += kModesPerBlock)
      a_.solve(lines_.data(), slab_.nm, m, std::min<std::size_t>(modes.end, m + kModesPerBlock));
#pragma omp barrier
#pragma omp master
    {
      if (mean_here) integrate_mean_mode(grid_, mean_rhs_, lines_.data(), slab_.nm);
      const double start = MPI_Wtime();
      to_levels_.run(lines_.data(), spectra_.data(), comm_, "MPI_Alltoallw (Poisson solve)");
      comm_seconds_ += MPI_Wtime() - start;
    }
#pragma omp barrier
    fft_.inverse_levels(spectra_.data(), phi.data(), levels.begin, levels.end);
  }
}

}  // namespace capsflow::fluid
