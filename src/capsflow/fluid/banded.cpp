#include "capsflow/fluid/banded.hpp"

#include <string>

#include "capsflow/core/error.hpp"

namespace capsflow::fluid {
namespace {

void check_pivot(double d, int row) {
  if (!(d > 0))
    throw NumericalError("banded LDL^T: non-positive pivot " + std::to_string(d) + " at row " + std::to_string(row) +
                         " (matrix not SPD)");
}

}  // namespace

void BatchedTridiagonal::factor(int n, std::size_t m, const std::vector<double>& diag,
                                const std::vector<double>& off) {
  n_ = n;
  m_ = m;
  inv_d_.assign(static_cast<std::size_t>(n) * m, 0.0);
  off_ = off;
  for (std::size_t q = 0; q < m; ++q) {
    double d = diag[q];
    check_pivot(d, 0);
    inv_d_[q] = 1.0 / d;
    for (int r = 1; r < n; ++r) {
      const double e = off[r - 1];
      // D_r = A_rr - L_{r,r-1}^2 D_{r-1}, L_{r,r-1} = e / D_{r-1}
      d = diag[r * m + q] - e * e * inv_d_[(r - 1) * m + q];
      check_pivot(d, r);
      inv_d_[r * m + q] = 1.0 / d;
    }
  }
}

void BatchedTridiagonal::solve(Complex* rhs, std::size_t stride, std::size_t m0, std::size_t m1) const {
  // Forward: y_r = b_r - L_{r,r-1} y_{r-1}.
  for (int r = 1; r < n_; ++r) {
    const double e = off_[r - 1];
    Complex* y = rhs + r * stride;
    const Complex* yp = rhs + (r - 1) * stride;
    const double* id = inv_d_.data() + (r - 1) * m_;
#pragma omp simd
    for (std::size_t q = m0; q < m1; ++q) y[q] -= (e * id[q]) * yp[q];
  }
  // Backward: x_r = y_r / D_r - L_{r+1,r} x_{r+1}.
  {
    Complex* x = rhs + (n_ - 1) * stride;
    const double* id = inv_d_.data() + (n_ - 1) * m_;
#pragma omp simd
    for (std::size_t q = m0; q < m1; ++q) x[q] *= id[q];
  }
  for (int r = n_ - 2; r >= 0; --r) {
    const double e = off_[r];
    Complex* x = rhs + r * stride;
    const Complex* xn = rhs + (r + 1) * stride;
    const double* id = inv_d_.data() + r * m_;
#pragma omp simd
    for (std::size_t q = m0; q < m1; ++q) x[q] = id[q] * (x[q] - e * xn[q]);
  }
}

void BatchedPentadiagonal::factor(int n, std::size_t m, const std::vector<double>& a0,
                                  const std::vector<double>& a1, const std::vector<double>& a2) {
  n_ = n;
  m_ = m;
  const std::size_t nm = static_cast<std::size_t>(n) * m;
  inv_d_.assign(nm, 0.0);
  l1_.assign(nm, 0.0);
  l2_.assign(nm, 0.0);
  for (std::size_t q = 0; q < m; ++q) {
    for (int r = 0; r < n; ++r) {
      const std::size_t at = r * m + q;
      // D_r = A_rr - L_{r,r-1}^2 D_{r-1} - L_{r,r-2}^2 D_{r-2}
      double d = a0[at];
      if (r >= 1) d -= l1_[at - m] * l1_[at - m] / inv_d_[at - m];
      if (r >= 2) d -= l2_[at - 2 * m] * l2_[at - 2 * m] / inv_d_[at - 2 * m];
      check_pivot(d, r);
      inv_d_[at] = 1.0 / d;
      // L_{r+1,r} D_r = A_{r+1,r} - L_{r+1,r-1} D_{r-1} L_{r,r-1}
      double s = r + 1 < n ? a1[at] : 0.0;
      if (r >= 1 && r + 1 < n) s -= l2_[at - m] * l1_[at - m] / inv_d_[at - m];
      l1_[at] = s / d;
      l2_[at] = r + 2 < n ? a2[at] / d : 0.0;
    }
  }
}

void BatchedPentadiagonal::solve(Complex* rhs, std::size_t stride, std::size_t m0, std::size_t m1) const {
  // Forward: y_r = b_r - L_{r,r-1} y_{r-1} - L_{r,r-2} y_{r-2}.
  for (int r = 1; r < n_; ++r) {
    Complex* y = rhs + r * stride;
    const Complex* y1 = rhs + (r - 1) * stride;
    const double* l1 = l1_.data() + (r - 1) * m_;
    if (r >= 2) {
      const Complex* y2 = rhs + (r - 2) * stride;
      const double* l2 = l2_.data() + (r - 2) * m_;
#pragma omp simd
      for (std::size_t q = m0; q < m1; ++q) y[q] -= l1[q] * y1[q] + l2[q] * y2[q];
    } else {
#pragma omp simd
      for (std::size_t q = m0; q < m1; ++q) y[q] -= l1[q] * y1[q];
    }
  }
  // Backward: x_r = y_r / D_r - L_{r+1,r} x_{r+1} - L_{r+2,r} x_{r+2}.
  for (int r = n_ - 1; r >= 0; --r) {
    Complex* x = rhs + r * stride;
    const double* id = inv_d_.data() + r * m_;
    const double* l1 = l1_.data() + r * m_;
    const double* l2 = l2_.data() + r * m_;
    if (r + 2 < n_) {
      const Complex* x1 = rhs + (r + 1) * stride;
      const Complex* x2 = rhs + (r + 2) * stride;
#pragma omp simd
      for (std::size_t q = m0; q < m1; ++q) x[q] = x[q] * id[q] - l1[q] * x1[q] - l2[q] * x2[q];
    } else if (r + 1 < n_) {
      const Complex* x1 = rhs + (r + 1) * stride;
#pragma omp simd
      for (std::size_t q = m0; q < m1; ++q) x[q] = x[q] * id[q] - l1[q] * x1[q];
    } else {
#pragma omp simd
      for (std::size_t q = m0; q < m1; ++q) x[q] *= id[q];
    }
  }
}

}  // namespace capsflow::fluid
