#pragma once
// Many small symmetric positive definite banded systems in y, one per Fourier mode, solved together.
//
// Storage is [row][mode] (modes contiguous, the inner, vectorisable index), matching the layout of
// the spectra after the batched x-z transform. The matrices are real, the right-hand sides complex
// (real and imaginary parts are two right-hand sides of the same real system). Factorisations are
// LDL^T without pivoting, which is backward stable for SPD matrices; they are computed once at
// setup and each solve is one forward and one backward sweep.
//
// Solves work on a range of modes [m0, m1) so callers can split the modes between threads; the
// arithmetic per mode does not depend on the split, so results are bitwise independent of it.
#include <cstddef>
#include <vector>

#include "capsflow/fluid/fft.hpp"

namespace capsflow::fluid {

// Tridiagonal SPD: diag[row][mode], off-diagonal off[row] (between row and row+1, the same for
// all modes), n rows, m modes.
class BatchedTridiagonal {
 public:
  BatchedTridiagonal() = default;
  // Throws NumericalError if a pivot is not positive (the matrix is not SPD).
  void factor(int n, std::size_t m, const std::vector<double>& diag, const std::vector<double>& off);
  // Solves in place; rhs[row*stride + mode], stride >= m.
  void solve(Complex* rhs, std::size_t stride, std::size_t m0, std::size_t m1) const;
  int rows() const { return n_; }

 private:
  int n_ = 0;
  std::size_t m_ = 0;
  std::vector<double> inv_d_;  // [row][mode] 1/pivot
  std::vector<double> off_;    // [row]
};

// Pentadiagonal SPD: a0 (diagonal), a1 (row, row+1), a2 (row, row+2), each [row][mode].
class BatchedPentadiagonal {
 public:
  BatchedPentadiagonal() = default;
  void factor(int n, std::size_t m, const std::vector<double>& a0, const std::vector<double>& a1,
              const std::vector<double>& a2);
  void solve(Complex* rhs, std::size_t stride, std::size_t m0, std::size_t m1) const;
  int rows() const { return n_; }

 private:
  int n_ = 0;
  std::size_t m_ = 0;
  std::vector<double> inv_d_, l1_, l2_;  // [row][mode]: 1/D, L(row+1,row), L(row+2,row)
};

}  // namespace capsflow::fluid
