#pragma once
// The per-mode part of the Stokes solve (stokes.hpp): for a range of Fourier modes of the x-z
// half spectrum, the factorised y-systems and the elimination that turns the force spectra into
// the velocity and pressure spectra.
//
// Why a class of its own: the threaded solver (stokes.hpp) owns all modes, while on MPI each rank
// owns a contiguous range of them after the transpose (slab_stokes.hpp). Both run this code, with
// the same arithmetic per mode, so they agree bitwise mode by mode.
//
// Spectra are [level][local mode] with stride count(): u, w and p on the Ny centre levels, v on
// the Ny + 1 y-face levels (the two walls included; they are set to 0). Inputs are the forward
// transforms of f (unnormalised); outputs are the spectra of u', v', w', p, unnormalised for the
// inverse transform. Units as in stokes.hpp.
#include <cstddef>
#include <vector>

#include "capsflow/fluid/banded.hpp"
#include "capsflow/fluid/fft.hpp"
#include "capsflow/fluid/grid.hpp"

namespace capsflow::fluid {

// Modes per call of ModeSolver::solve in the solvers' loops. Its passes read runs of this many
// contiguous modes on each of the Ny levels (33 KB apart at 64^3); runs of 4 KB and more let the
// hardware prefetcher stream them: the per-mode solves took 0.94 of the time of the transforms
// with 64 modes, 0.76 with 128 and 0.70-0.73 with 256-1024 (built-in case, 1 thread, perf;
// 2026-12-19). Fusing the passes level by level was tried as well and gained nothing measurable.
inline constexpr std::size_t kModesPerBlock = 256;

struct StokesCoefficients {
  double alpha = 0.0;  // coefficient of u (rho/dt), >= 0
  double beta = 1.0;   // coefficient of -Lap u (viscosity, or viscosity/2 for Crank-Nicolson), > 0
};

// The x-z Fourier symbols of the staggered operators, per mode of the half spectrum
// (mode = ix*(Nz/2+1) + kz), for all modes or for the range [first, first + count).
struct ModeSymbols {
  std::vector<Complex> gx, gz;  // gradient centre -> face (x, z); divergence symbol is -conj
  std::vector<double> k2;       // modified wavenumber squared |gx|^2 + |gz|^2, units 1/length^2
  explicit ModeSymbols(const Grid& g);
  ModeSymbols(const Grid& g, std::size_t first, std::size_t count);
};

class ModeSolver {
 public:
  // Modes [first, first + count) of the grid's half spectrum. Throws ConfigError for alpha < 0 or
  // beta <= 0, or a range outside the spectrum.
  ModeSolver(const Grid& grid, StokesCoefficients c, std::size_t first, std::size_t count);

  // Factorises again for new coefficients (allocates; not for every step).
  void set_coefficients(StokesCoefficients c);

  // Solves local modes [m0, m1) in place (see the header comment for the layout).
  void solve(Complex* u, Complex* v, Complex* w, Complex* p, std::size_t m0, std::size_t m1) const;

  std::size_t first() const { return first_; }
  std::size_t count() const { return count_; }
  StokesCoefficients coefficients() const { return c_; }
  const ModeSymbols& symbols() const { return sym_; }
  // Bytes of the factorisations and the per-mode coefficients.
  std::size_t memory_bytes() const;

 private:
  void factorise();
  void solve_mean_mode(const Complex* v, Complex* p) const;

  Grid grid_;
  StokesCoefficients c_;
  std::size_t first_, count_;
  ModeSymbols sym_;
  BatchedTridiagonal h_centre_;           // H_c for all modes, Ny rows
  BatchedPentadiagonal a_face_;           // k2 H_f + D^T H_c D, Ny-1 rows
  std::vector<double> h_diag_, inv_k2_;  // per mode: alpha + beta k2 + 2 beta/hy^2, 1/k2 (0 for the mean)
};

}  // namespace capsflow::fluid
