#pragma once
// The discrete Poisson equation at the cell centres, Lap_h phi = r, with x and z periodic and
// homogeneous Neumann walls (d phi/dy = 0 at y = +-Ly/2): Lap_h = Div_h Grad_h of operators.hpp with
// the wall-normal gradient set to 0 on the wall faces, so for phi = Div_h of a face field that
// vanishes on the walls this inverts exactly what divergence() computes.
//
// Method: FFT in x-z; per mode (k2 > 0) the SPD tridiagonal system (k2 - D_yy) phi = -r in y, with
// the Neumann rows (k2 + 1/hy^2 on the diagonal at the two wall levels); the mean mode (k2 = 0) is
// singular and is integrated directly: the flux (phi_{j+1} - phi_j)/hy is the running sum of
// hy r_j from the bottom wall, and phi = 0 on the bottom level (the free constant; the caller
// fixes it). The top-wall condition then holds when sum(r) = 0, the solvability condition; a
// nonzero sum is ignored (it would be a flux through the top wall). Units: phi in [r] * length^2.
// Everything is allocated in the constructor; solve() allocates nothing.
#include <cstddef>
#include <vector>

#include "capsflow/fluid/banded.hpp"
#include "capsflow/fluid/fft.hpp"
#include "capsflow/fluid/grid.hpp"

namespace capsflow::fluid {

// The per-mode y-systems (k2 - D_yy) of the modes [first, first + count) of g's half spectrum,
// factorised (the mean mode's a regular dummy); the whole grid's and a slab's (slab_poisson.hpp)
// are the same numbers mode by mode.
BatchedTridiagonal neumann_systems(const Grid& g, std::size_t first, std::size_t count);
// The mean mode's y-line, line[r * stride] for the Ny levels r, from the plane means of r per
// level (the integration described above).
void integrate_mean_mode(const Grid& g, const std::vector<double>& mean_rhs, Complex* line, std::size_t stride);

class NeumannPoisson {
 public:
  NeumannPoisson(const Grid& grid, int threads = 1, Planning planning = Planning::measure);

  // rhs and phi: centre fields (they may not alias). phi is 0 in the mean over the bottom level.
  void solve(const RealArray& rhs, RealArray& phi);

  const Grid& grid() const { return grid_; }

 private:
  Grid grid_;
  int threads_;
  std::size_t modes_;
  PlaneFft fft_;
  SpectralArray spectrum_;  // [level][mode]
  BatchedTridiagonal a_;    // k2 - D_yy (mean mode: a regular dummy, overwritten by solve_mean_mode)
  std::vector<double> mean_rhs_;  // plane means of r per level
};

}  // namespace capsflow::fluid
