#include "capsflow/fluid/mode_solver.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "capsflow/core/error.hpp"

namespace capsflow::fluid {
namespace {

// Entry (c, c2) of H_c = alpha + beta k2 - beta D_yy on the centre levels 0..n-1, with the wall
// ghost u_{-1} = -u_0 (and u_n = -u_{n-1}) that puts u = 0 on the wall faces.
double h_centre(int c, int c2, int n, double a, double b) {
  if (c < 0 || c >= n || c2 < 0 || c2 >= n) return 0.0;
  if (c == c2) return a + 2 * b + ((c == 0 || c == n - 1) ? b : 0.0);
  return std::abs(c - c2) == 1 ? -b : 0.0;
}

void check_coefficients(StokesCoefficients c) {
  if (!(c.alpha >= 0) || !(c.beta > 0)) throw ConfigError("Stokes solver needs alpha >= 0 and beta > 0");
}

}  // namespace

ModeSymbols::ModeSymbols(const Grid& g) : ModeSymbols(g, 0, static_cast<std::size_t>(g.nx) * (g.nz / 2 + 1)) {}

ModeSymbols::ModeSymbols(const Grid& g, std::size_t first, std::size_t count) {
  const int nzh = g.nz / 2 + 1;
  gx.resize(count);
  gz.resize(count);
  k2.resize(count);
  const Complex i1(0.0, 1.0);
  for (std::size_t l = 0; l < count; ++l) {
    const std::size_t q = first + l;
    const int ix = static_cast<int>(q / nzh), kz = static_cast<int>(q % nzh);
    const double tx = 2 * std::numbers::pi * ix / g.nx;  // theta_x = kx hx
    const double tz = 2 * std::numbers::pi * kz / g.nz;
    // (p_i - p_{i-1})/h  ->  (1 - e^{-i theta})/h  (FFTW forward sign -i).
    gx[l] = (1.0 - std::exp(-i1 * tx)) / g.hx;
    gz[l] = (1.0 - std::exp(-i1 * tz)) / g.hz;
    const double sx = 2 / g.hx * std::sin(tx / 2), sz = 2 / g.hz * std::sin(tz / 2);
    k2[l] = sx * sx + sz * sz;
  }
}

ModeSolver::ModeSolver(const Grid& grid, StokesCoefficients c, std::size_t first, std::size_t count)
    : grid_(grid), c_(c), first_(first), count_(count), sym_(grid, first, count) {
  check_coefficients(c);
  const std::size_t modes = static_cast<std::size_t>(grid.nx) * (grid.nz / 2 + 1);
  if (first > modes || count > modes - first)
    throw ConfigError("Stokes modes [" + std::to_string(first) + ", " + std::to_string(first + count) +
                      ") outside the " + std::to_string(modes) + " modes of the grid");
  factorise();
}

void ModeSolver::set_coefficients(StokesCoefficients c) {
  check_coefficients(c);
  c_ = c;
  factorise();
}

std::size_t ModeSolver::memory_bytes() const {
  const std::size_t ny = grid_.ny;
  return count_ * ny * sizeof(double) + 3 * count_ * (ny - 1) * sizeof(double) + 2 * count_ * sizeof(double) +
         3 * count_ * sizeof(Complex);
}

void ModeSolver::factorise() {
  const int n = grid_.ny;
  const std::size_t M = count_;
  const double hy = grid_.hy, b = c_.beta / (hy * hy);
  std::vector<double> diag(M * n);
  for (int r = 0; r < n; ++r)
    for (std::size_t q = 0; q < M; ++q) diag[r * M + q] = h_centre(r, r, n, c_.alpha + c_.beta * sym_.k2[q], b);
  h_centre_.factor(n, M, diag, std::vector<double>(n, -b));
  h_diag_.resize(M);
  inv_k2_.resize(M);
  for (std::size_t q = 0; q < M; ++q) {
    h_diag_[q] = c_.alpha + c_.beta * sym_.k2[q] + 2 * b;  // interior diagonal of H_c
    inv_k2_[q] = (first_ + q == 0) ? 0.0 : 1.0 / sym_.k2[q];
  }

  // A = k2 H_f + D^T H_c D on interior faces j = 1..n-1 (row j-1); (D v)_c = (v_{c+1} - v_c)/hy, so
  // (D^T H_c D)_{j,l} = [H(j-1,l-1) - H(j-1,l) - H(j,l-1) + H(j,l)] / hy^2.
  const int nf = n - 1;
  std::vector<double> a0(M * nf), a1(M * nf, 0.0), a2(M * nf, 0.0);
  for (std::size_t q = 0; q < M; ++q) {
    const double a = c_.alpha + c_.beta * sym_.k2[q], k2 = sym_.k2[q];
    auto btb = [&](int j, int l) {
      return (h_centre(j - 1, l - 1, n, a, b) - h_centre(j - 1, l, n, a, b) - h_centre(j, l - 1, n, a, b) +
              h_centre(j, l, n, a, b)) / (hy * hy);
    };
    for (int j = 1; j <= nf; ++j) {
      const std::size_t at = (j - 1) * M + q;
      a0[at] = k2 * (a + 2 * b) + btb(j, j);
      if (j + 1 <= nf) a1[at] = k2 * (-b) + btb(j, j + 1);
      if (j + 2 <= nf) a2[at] = btb(j, j + 2);
    }
  }
  a_face_.factor(nf, M, a0, a1, a2);
}

void ModeSolver::solve(Complex* fu, Complex* fv, Complex* fw, Complex* fp, std::size_t m0, std::size_t m1) const {
  const int n = grid_.ny;
  const std::size_t M = count_;
  const double hy = grid_.hy, ihy = 1.0 / hy;
  const double s = 1.0 / (static_cast<double>(grid_.nx) * grid_.nz);  // FFT normalisation
  const double b = c_.beta / (hy * hy);
  const Complex* gx = sym_.gx.data();
  const Complex* gz = sym_.gz.data();
  const double* k2 = sym_.k2.data();
  const bool has_mean = first_ == 0 && m0 == 0;  // local mode 0 is the mean mode kx = kz = 0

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
  if (has_mean) solve_mean_mode(fv, fp);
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
  if (has_mean)
    for (int j = 0; j <= n; ++j) fv[j * M] = 0.0;
  // 4. p_c = -(r_c + (H_c q)_c)/k2, q = D v at centres, ghosts q_{-1} = -q_0, q_n = -q_{n-1}.
  const std::size_t q0 = has_mean ? std::max<std::size_t>(m0, 1) : m0;  // the mean mode is done on its own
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

void ModeSolver::solve_mean_mode(const Complex* fv, Complex* fp) const {
  // kx = kz = 0: continuity with v = 0 on the walls forces v = 0; the mean y-momentum
  // (p_j - p_{j-1})/hy = f_y,j fixes p up to a constant, chosen so the mean pressure is zero.
  const int n = grid_.ny;
  const std::size_t M = count_;
  const double s = 1.0 / (static_cast<double>(grid_.nx) * grid_.nz);
  fp[0] = 0.0;
  Complex sum = 0.0;
  for (int j = 1; j < n; ++j) {
    fp[j * M] = fp[(j - 1) * M] + grid_.hy * s * fv[j * M];
    sum += fp[j * M];
  }
  const Complex mean = sum / static_cast<double>(n);
  for (int j = 0; j < n; ++j) fp[j * M] -= mean;
}

}  // namespace capsflow::fluid
