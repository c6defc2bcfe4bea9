// Catches: wrong LDL^T recurrences in the batched tridiagonal/pentadiagonal solvers (checked
// against a dense Eigen solve for many random SPD systems), solves that touch modes outside their
// range, and a non-SPD matrix slipping through without a NumericalError.
#include "capsflow/fluid/banded.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "capsflow/core/error.hpp"

using namespace capsflow;
using namespace capsflow::fluid;

namespace {

std::vector<Complex> random_rhs(int n, std::size_t m, std::mt19937& rng) {
  std::uniform_real_distribution<double> d(-1, 1);
  std::vector<Complex> b(n * m);
  for (auto& x : b) x = Complex(d(rng), d(rng));
  return b;
}

}  // namespace

TEST(BatchedTridiagonal, MatchesDenseSolve) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> d(0, 1);
  const int n = 13;
  const std::size_t m = 7;
  std::vector<double> diag(n * m), off(n - 1);
  for (auto& e : off) e = -0.5 - d(rng);
  for (auto& a : diag) a = 3.5 + d(rng);  // diagonally dominant => SPD
  BatchedTridiagonal t;
  t.factor(n, m, diag, off);
  auto b = random_rhs(n, m, rng);
  auto x = b;
  t.solve(x.data(), m, 0, m);
  for (std::size_t q = 0; q < m; ++q) {
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXcd rhs(n);
    for (int r = 0; r < n; ++r) {
      A(r, r) = diag[r * m + q];
      if (r + 1 < n) A(r, r + 1) = A(r + 1, r) = off[r];
      rhs(r) = b[r * m + q];
    }
    const Eigen::VectorXcd ref = A.cast<Complex>().lu().solve(rhs);
    for (int r = 0; r < n; ++r) EXPECT_LT(std::abs(ref(r) - x[r * m + q]), 1e-14) << "mode " << q << " row " << r;
  }
}

TEST(BatchedPentadiagonal, MatchesDenseSolve) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> d(-1, 1);
  for (int n : {1, 2, 3, 11}) {
    const std::size_t m = 5;
    std::vector<double> a0(n * m), a1(n * m), a2(n * m);
    for (std::size_t i = 0; i < a0.size(); ++i) {
      a1[i] = d(rng);
      a2[i] = d(rng);
      a0[i] = 5 + d(rng);
    }
    BatchedPentadiagonal p;
    p.factor(n, m, a0, a1, a2);
    auto b = random_rhs(n, m, rng);
    auto x = b;
    p.solve(x.data(), m, 0, m);
    for (std::size_t q = 0; q < m; ++q) {
      Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
      Eigen::VectorXcd rhs(n);
      for (int r = 0; r < n; ++r) {
        A(r, r) = a0[r * m + q];
        if (r + 1 < n) A(r, r + 1) = A(r + 1, r) = a1[r * m + q];
        if (r + 2 < n) A(r, r + 2) = A(r + 2, r) = a2[r * m + q];
        rhs(r) = b[r * m + q];
      }
      const Eigen::VectorXcd ref = A.cast<Complex>().lu().solve(rhs);
      for (int r = 0; r < n; ++r) EXPECT_LT(std::abs(ref(r) - x[r * m + q]), 1e-13) << "n " << n << " mode " << q;
    }
  }
}

TEST(BatchedPentadiagonal, SolvesOnlyItsModeRange) {
  const int n = 6;
  const std::size_t m = 8;
  std::vector<double> a0(n * m, 6.0), a1(n * m, -1.0), a2(n * m, 0.5);
  BatchedPentadiagonal p;
  p.factor(n, m, a0, a1, a2);
  std::mt19937 rng(3);
  auto b = random_rhs(n, m, rng);
  auto x = b;
  p.solve(x.data(), m, 2, 5);
  for (int r = 0; r < n; ++r)
    for (std::size_t q : {0u, 1u, 5u, 6u, 7u}) EXPECT_EQ(x[r * m + q], b[r * m + q]);
}

TEST(BandedFactor, RejectsMatricesThatAreNotPositiveDefinite) {
  BatchedTridiagonal t;
  EXPECT_THROW(t.factor(3, 1, {1.0, 1.0, 1.0}, {-2.0, -2.0}), NumericalError);
  BatchedPentadiagonal p;
  EXPECT_THROW(p.factor(2, 1, {1.0, -1.0}, {0.0, 0.0}, {0.0, 0.0}), NumericalError);
}
