#pragma once
// Exact discrete solve of the (generalised) Stokes problem on the MAC grid, one Fourier mode at a time.
//
// Solves, for the perturbation u' (zero on both walls) and the pressure p,
//     alpha u' - beta Lap_h u' + Grad_h p = f,     Div_h u' = 0,
// where Lap_h, Grad_h, Div_h are the second-order staggered operators of operators.hpp (walls on
// y-faces, u and w at the walls by the ghost value u_{-1} = -u_0). alpha = 0, beta = mu gives steady
// Stokes; alpha = Re/dt, beta = mu/2 gives the Crank-Nicolson step of navier_stokes.hpp. Units:
// f force per volume (mu*shear rate/length), alpha in rho/time, beta in mu, p in mu*shear rate.
//
// Method (docs/fluid.md): FFT in x and z turns Grad_h, Div_h into the symbols g_x = (1 - e^{-i th_x})/hx,
// g_z likewise (divergence -conj(g)), and the horizontal Laplacian into -k2 with the modified
// wavenumber k2 = |g_x|^2 + |g_z|^2. Per mode (k2 > 0), with H = alpha - beta (D_yy - k2) (SPD):
//     H_c u + g_x p = f_x,  H_c w + g_z p = f_z,  H_f v + G p = f_y,  -conj(g_x) u - conj(g_z) w + D v = 0.
// Eliminating u, w: p = -(r + H_c D v)/k2 with r = -(conj(g_x) f_x + conj(g_z) f_z); then
//     (k2 H_f + D^T H_c D) v = k2 f_y + G r,   a pentadiagonal SPD system on the interior y-faces,
// then u, w from the tridiagonal H_c solves. The mode kx = kz = 0 has v = 0 and p from the mean
// y-momentum (mean pressure zero). The result satisfies the discrete equations to round-off.
// Forces on the wall faces (v levels 0 and Ny) do no work and are ignored.
//
// The per-mode part is mode_solver.hpp's. All factorisations are computed in the constructor; memory: 3 doubles per (mode, interior face)
// for the pentadiagonal, 1 per (mode, centre level) for the tridiagonal, plus 4 complex spectra.
#include <cstddef>
#include <vector>

#include "capsflow/fluid/base_flow.hpp"
#include "capsflow/fluid/fft.hpp"
#include "capsflow/fluid/grid.hpp"
#include "capsflow/fluid/mode_solver.hpp"

namespace capsflow::fluid {

class StokesSolver {
 public:
  StokesSolver(const Grid& grid, StokesCoefficients c, int threads = 1, Planning planning = Planning::measure);

  // The perturbation problem above: f read, u (zero walls; v wall levels set to 0) and p written.
  void solve_perturbation(const StaggeredVector& f, StaggeredVector& u, RealArray& p);

  // Steady Stokes (alpha must be 0) with the walls sliding as base says: out.u = (c + s y, 0, 0) + u',
  // out.p = p. The base flow's pressure gradient is not added here: it is part of f (set_drive).
  void solve(const StaggeredVector& f, FlowField& out, const BaseFlow& base = BaseFlow::shear());

  // The FFTs one solve does (3 forward, 4 inverse), on the solver's buffers: the floor of its cost.
  void transforms_only(const StaggeredVector& f, StaggeredVector& u, RealArray& p);

  // New coefficients (a Navier-Stokes step of another length): the per-mode factorisations are
  // computed again, the FFT plans and buffers kept. Allocates; not for every step.
  void set_coefficients(StokesCoefficients c);

  const Grid& grid() const { return grid_; }
  StokesCoefficients coefficients() const { return modes_solver_.coefficients(); }
  int threads() const { return threads_; }
  const ModeSymbols& symbols() const { return modes_solver_.symbols(); }
  // Bytes held by factorisations and spectral buffers.
  std::size_t memory_bytes() const;

 private:
  void solve_in_one_region(const StaggeredVector& f, StaggeredVector& u, RealArray& p, const BaseFlow* walls);
  struct LevelShare {
    ItemRange centres, faces;
  };
  LevelShare levels_of_thread() const;
  void forward_share(const StaggeredVector& f, const LevelShare& share);
  void inverse_share(StaggeredVector& u, RealArray& p, const LevelShare& share);
  void add_walls(const BaseFlow& base, StaggeredVector& u, ItemRange levels) const;

  Grid grid_;
  int threads_;
  std::size_t modes_;
  ModeSolver modes_solver_;  // all modes of the half spectrum
  PlaneFft fft_centre_, fft_yface_;
  SpectralArray su_, sv_, sw_, sp_;  // spectra [level][mode]
};

}  // namespace capsflow::fluid
