#include "capsflow/fluid/stokes.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "capsflow/core/error.hpp"

namespace capsflow::fluid {
namespace {

// Modes per call of solve_modes. Its passes read runs of kBlock contiguous modes on each of the
// Ny levels (33 KB apart at 64^3); runs of 4 KB and more let the hardware prefetcher stream them:
// the per-mode solves took 0.94 of the time of the transforms with 64 modes, 0.76 with 128 and
// 0.70-0.73 with 256-1024 (built-in case, 1 thread, perf; 2026-12-19). Fusing solve_modes' passes
// level by level was tried as well and gained nothing measurable (0.70-0.74 either way).
constexpr std::size_t kBlock = 256;

// Entry (c, c2) of H_c = alpha + beta k2 - beta D_yy on the centre levels 0..n-1, with the wall
// ghost u_{-1} = -u_0 (and u_n = -u_{n-1}) that puts u = 0 on the wall faces.
double h_centre(int c, int c2, int n, double a, double b) {
  if (c < 0 || c >= n || c2 < 0 || c2 >= n) return 0.0;
  if (c == c2) return a + 2 * b + ((c == 0 || c == n - 1) ? b : 0.0);
  return std::abs(c - c2) == 1 ? -b : 0.0;
}

}  // namespace

ModeSymbols::ModeSymbols(const Grid& g) {
  const int nzh = g.nz / 2 + 1;
  const std::size_t m = static_cast<std::size_t>(g.nx) * nzh;
  gx.resize(m);
  gz.resize(m);
  k2.resize(m);
  const Complex i1(0.0, 1.0);
  for (int ix = 0; ix < g.nx; ++ix) {
    const double tx = 2 * std::numbers::pi * ix / g.nx;  // theta_x = kx hx
    for (int kz = 0; kz < nzh; ++kz) {
      const double tz = 2 * std::numbers::pi * kz / g.nz;
      const std::size_t q = static_cast<std::size_t>(ix) * nzh + kz;
      // (p_i - p_{i-1})/h  ->  (1 - e^{-i theta})/h  (FFTW forward sign -i).
      gx[q] = (1.0 - std::exp(-i1 * tx)) / g.hx;
      gz[q] = (1.0 - std::exp(-i1 * tz)) / g.hz;
      const double sx = 2 / g.hx * std::sin(tx / 2), sz = 2 / g.hz * std::sin(tz / 2);
      k2[q] = sx * sx + sz * sz;
    }
  }
}

StokesSolver::StokesSolver(const Grid& grid, StokesCoefficients c, int threads, Planning planning)
    : grid_(grid),
      c_(c),
      threads_(std::max(1, threads)),
      modes_(static_cast<std::size_t>(grid.nx) * (grid.nz / 2 + 1)),
      sym_(grid),
      fft_centre_(grid.nx, grid.nz, grid.ny, threads_, planning),
      fft_yface_(grid.nx, grid.nz, grid.ny + 1, threads_, planning),
      su_(modes_ * grid.ny),
      sv_(modes_ * (grid.ny + 1)),
      sw_(modes_ * grid.ny),
      sp_(modes_ * grid.ny) {
  if (!(c.alpha >= 0) || !(c.beta > 0))
    throw ConfigError("Stokes solver needs alpha >= 0 and beta > 0");
  factorise();
}

void StokesSolver::set_coefficients(StokesCoefficients c) {
  if (!(c.alpha >= 0) || !(c.beta > 0)) throw ConfigError("Stokes solver needs alpha >= 0 and beta > 0");
  c_ = c;
  factorise();
}

std::size_t StokesSolver::memory_bytes() const {
  const std::size_t ny = grid_.ny;
  return modes_ * ny * sizeof(double) + 3 * modes_ * (ny - 1) * sizeof(double) +
         modes_ * (4 * ny + 1) * sizeof(Complex) + 3 * modes_ * sizeof(Complex);
}

void StokesSolver::factorise() {
  const int n = grid_.ny;
  const double hy = grid_.hy, b = c_.beta / (hy * hy);
  std::vector<double> diag(modes_ * n);
  for (int r = 0; r < n; ++r)
    for (std::size_t q = 0; q < modes_; ++q) diag[r * modes_ + q] = h_centre(r, r, n, c_.alpha + c_.beta * sym_.k2[q], b);
  h_centre_.factor(n, modes_, diag, std::vector<double>(n, -b));
  h_diag_.resize(modes_);
  inv_k2_.resize(modes_);
  for (std::size_t q = 0; q < modes_; ++q) {
    h_diag_[q] = c_.alpha + c_.beta * sym_.k2[q] + 2 * b;  // interior diagonal of H_c
    inv_k2_[q] = q == 0 ? 0.0 : 1.0 / sym_.k2[q];
  }

  // A = k2 H_f + D^T H_c D on interior faces j = 1..n-1 (row j-1); (D v)_c = (v_{c+1} - v_c)/hy, so
  // (D^T H_c D)_{j,l} = [H(j-1,l-1) - H(j-1,l) - H(j,l-1) + H(j,l)] / hy^2.
  const int nf = n - 1;
  std::vector<double> a0(modes_ * nf), a1(modes_ * nf, 0.0), a2(modes_ * nf, 0.0);
  for (std::size_t q = 0; q < modes_; ++q) {
    const double a = c_.alpha + c_.beta * sym_.k2[q], k2 = sym_.k2[q];
    auto btb = [&](int j, int l) {
      return (h_centre(j - 1, l - 1, n, a, b) - h_centre(j - 1, l, n, a, b) - h_centre(j, l - 1, n, a, b) +
              h_centre(j, l, n, a, b)) / (hy * hy);
    };
    for (int j = 1; j <= nf; ++j) {
      const std::size_t at = (j - 1) * modes_ + q;
      a0[at] = k2 * (a + 2 * b) + btb(j, j);
      if (j + 1 <= nf) a1[at] = k2 * (-b) + btb(j, j + 1);
      if (j + 2 <= nf) a2[at] = btb(j, j + 2);
    }
  }
  a_face_.factor(nf, modes_, a0, a1, a2);
}

void StokesSolver::solve_modes(std::size_t m0, std::size_t m1) {
  const int n = grid_.ny;
  const std::size_t M = modes_;
  const double hy = grid_.hy, ihy = 1.0 / hy;
  const double s = 1.0 / (static_cast<double>(grid_.nx) * grid_.nz);  // FFT normalisation
  const double b = c_.beta / (hy * hy);
  Complex *fu = su_.data(), *fv = sv_.data(), *fw = sw_.data(), *fp = sp_.data();
  const Complex* gx = sym_.gx.data();
  const Complex* gz = sym_.gz.data();
  const double* k2 = sym_.k2.data();

  // 1. Normalise; r = -(conj(gx) fx + conj(gz) fz) into the pressure buffer.
  for (int c = 0; c < n; ++c) {
    Complex *u = fu + c * M, *w = fw + c * M, *r = fp + c * M;
#pragma omp simd
    for (std::size_t q = m0; q < m1; ++q) {
      u[q] *= s;
      w[q] *= s;
      r[q] = -(std::conj(gx[q]) * u[q] + std::conj(gz[q]) * w[q]);
    }
  }
  // The mean mode needs the y-force before step 2 overwrites it; its v is 0 (set after step 3).
  if (m0 == 0) solve_mean_mode();
  // 2. Right-hand side of the v system: k2 f_y + (r_j - r_{j-1})/hy on interior faces.
  for (int j = 1; j < n; ++j) {
    Complex* v = fv + j * M;
    const Complex *r = fp + j * M, *rm = fp + (j - 1) * M;
#pragma omp simd
    for (std::size_t q = m0; q < m1; ++q) v[q] = k2[q] * (s * v[q]) + (r[q] - rm[q]) * ihy;
  }
  std::fill(fv + m0, fv + m1, Complex(0.0));
  std::fill(fv + n * M + m0, fv + n * M + m1, Complex(0.0));
  // 3. v on the interior faces.
  a_face_.solve(fv + M, M, m0, m1);
  if (m0 == 0)
    for (int j = 0; j <= n; ++j) fv[j * M] = 0.0;
  // 4. p_c = -(r_c + (H_c q)_c)/k2, q = D v at centres, ghosts q_{-1} = -q_0, q_n = -q_{n-1}.
  const std::size_t q0 = std::max<std::size_t>(m0, 1);  // the mean mode is done on its own
  const double* ik2 = inv_k2_.data();
  const double* hd = h_diag_.data();
  for (int c = 0; c < n; ++c) {
    const Complex *vl = fv + c * M, *vu = fv + (c + 1) * M;
    // q below and above, with the ghost -q_c at the walls folded into the diagonal of H_c.
    const Complex* vll = c > 0 ? fv + (c - 1) * M : nullptr;
    const Complex* vuu = c + 1 < n ? fv + (c + 2) * M : nullptr;
    const double wall = (c == 0 ? b : 0.0) + (c + 1 == n ? b : 0.0);
    Complex* p = fp + c * M;
#pragma omp simd
    for (std::size_t q = q0; q < m1; ++q) {
      const Complex qc = (vu[q] - vl[q]) * ihy;
      const Complex qm = vll != nullptr ? (vl[q] - vll[q]) * ihy : Complex(0.0);
      const Complex qp = vuu != nullptr ? (vuu[q] - vu[q]) * ihy : Complex(0.0);
      const Complex hq = (hd[q] + wall) * qc - b * (qm + qp);
      p[q] = -(p[q] + hq) * ik2[q];
    }
  }
  // 5. u, w from H_c u = f_x - gx p, H_c w = f_z - gz p.
  for (int c = 0; c < n; ++c) {
    Complex *u = fu + c * M, *w = fw + c * M;
    const Complex* p = fp + c * M;
#pragma omp simd
    for (std::size_t q = m0; q < m1; ++q) {
      u[q] -= gx[q] * p[q];
      w[q] -= gz[q] * p[q];
    }
  }
  h_centre_.solve(fu, M, m0, m1);
  h_centre_.solve(fw, M, m0, m1);
}

void StokesSolver::solve_mean_mode() {
  // kx = kz = 0: continuity with v = 0 on the walls forces v = 0; the mean y-momentum
  // (p_j - p_{j-1})/hy = f_y,j fixes p up to a constant, chosen so the mean pressure is zero.
  const int n = grid_.ny;
  const std::size_t M = modes_;
  const double s = 1.0 / (static_cast<double>(grid_.nx) * grid_.nz);
  const Complex* fv = sv_.data();
  Complex* fp = sp_.data();
  fp[0] = 0.0;
  Complex sum = 0.0;
  for (int j = 1; j < n; ++j) {
    fp[j * M] = fp[(j - 1) * M] + grid_.hy * s * fv[j * M];
    sum += fp[j * M];
  }
  const Complex mean = sum / static_cast<double>(n);
  for (int j = 0; j < n; ++j) fp[j * M] -= mean;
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
    // Every thread the same number of modes (within one), in blocks of at most kBlock.
    const ItemRange modes = thread_share(static_cast<int>(modes_), omp_get_thread_num(), omp_get_num_threads());
    for (std::size_t m = modes.begin; m < static_cast<std::size_t>(modes.end); m += kBlock)
      solve_modes(m, std::min<std::size_t>(modes.end, m + kBlock));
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
  if (c_.alpha != 0.0) throw UnsupportedError("StokesSolver::solve with moving walls needs alpha = 0");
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
