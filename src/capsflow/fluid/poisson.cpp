#include "capsflow/fluid/poisson.hpp"

#include <algorithm>

#include "capsflow/fluid/stokes.hpp"

namespace capsflow::fluid {

BatchedTridiagonal neumann_systems(const Grid& g, std::size_t first, std::size_t count) {
  const int n = g.ny;
  const double b = 1 / (g.hy * g.hy);
  const ModeSymbols sym(g, first, count);
  std::vector<double> diag(count * n);
  for (int r = 0; r < n; ++r)
    for (std::size_t q = 0; q < count; ++q) {
      // Neumann: the ghost phi_{-1} = phi_0 removes one b from the wall rows. The mean mode keeps
      // 2b (a Dirichlet-like SPD dummy) because its true matrix is singular.
      const bool wall_row = (r == 0 || r == n - 1) && first + q != 0;
      diag[r * count + q] = sym.k2[q] + (wall_row ? b : 2 * b);
    }
  BatchedTridiagonal a;
  a.factor(n, count, diag, std::vector<double>(n, -b));
  return a;
}

void integrate_mean_mode(const Grid& g, const std::vector<double>& mean_rhs, Complex* line, std::size_t stride) {
  // Plane means: (phi_{j+1} - 2 phi_j + phi_{j-1})/hy^2 = r_j with phi_{-1} = phi_0. The flux
  // F_{j+1/2} = (phi_{j+1} - phi_j)/hy obeys F_{j+1/2} = F_{j-1/2} + hy r_j from F_{-1/2} = 0.
  const double hy = g.hy;
  double flux = 0, phi = 0;
  for (int r = 0; r < g.ny; ++r) {
    line[r * stride] = Complex(phi, 0.0);
    flux += hy * mean_rhs[r];
    phi += hy * flux;
  }
}

NeumannPoisson::NeumannPoisson(const Grid& grid, int threads, Planning planning)
    : grid_(grid),
      threads_(std::max(1, threads)),
      modes_(static_cast<std::size_t>(grid.nx) * (grid.nz / 2 + 1)),
      fft_(grid.nx, grid.nz, grid.ny, threads_, planning),
      spectrum_(modes_ * grid.ny),
      a_(neumann_systems(grid, 0, modes_)),
      mean_rhs_(static_cast<std::size_t>(grid.ny)) {}

void NeumannPoisson::solve(const RealArray& rhs, RealArray& phi) {
  fft_.forward(rhs.data(), spectrum_.data());
  // (k2 - D_yy) phi = -r, and 1/(Nx Nz) for the unnormalised transform pair.
  const double s = -1.0 / (static_cast<double>(grid_.nx) * grid_.nz);
  const std::size_t total = modes_ * static_cast<std::size_t>(grid_.ny);
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (std::size_t q = 0; q < total; ++q) spectrum_[q] *= s;
  for (int r = 0; r < grid_.ny; ++r) mean_rhs_[r] = -spectrum_[r * modes_].real();  // plane mean of r
  const std::size_t blocks = (modes_ + kModesPerBlock - 1) / kModesPerBlock;
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (std::size_t b = 0; b < blocks; ++b) a_.solve(spectrum_.data(), modes_, b * kModesPerBlock, std::min(modes_, (b + 1) * kModesPerBlock));
  integrate_mean_mode(grid_, mean_rhs_, spectrum_.data(), modes_);
  fft_.inverse(spectrum_.data(), phi.data());
}

}  // namespace capsflow::fluid
