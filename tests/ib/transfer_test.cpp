// Immersed-boundary transfer. Catches: kernels that break Peskin's moment
// conditions, spreading that loses force or torque, spreading and
// interpolation that are not adjoint, linear fields not interpolated
// exactly, periodic wrap errors, a kernel reaching through a wall, and
// results that depend on the thread count.
#include "capsflow/ib/transfer.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>
#include <random>

#include "capsflow/core/error.hpp"

using namespace capsflow;
using namespace capsflow::ib;

namespace {
// A u-like lattice: periodic x and z on [-L/2, L/2), cell-centred in y between walls at +-Ly/2.
Lattice test_lattice(int n = 16, double L = 4.0) {
  const double h = L / n;
  return {{n, -L / 2, h, true}, {n, -L / 2 + h / 2, h, false}, {n, -L / 2 + h / 2, h, true}};
}
std::vector<Vec3> random_points(int count, double half, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-half, half);
  std::vector<Vec3> p(static_cast<std::size_t>(count));
  for (auto& x : p) x = {d(rng), 0.5 * d(rng), d(rng)};
  return p;
}
}  // namespace

TEST(Kernels, PeskinMomentConditions) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> d(0, 1);
  for (int t = 0; t < 200; ++t) {
    const double r = d(rng);
    double s0 = 0, s1 = 0, even = 0, sq = 0, t0 = 0, t1 = 0;
    for (int j = -4; j <= 4; ++j) {
      const double f = peskin4(r - j), g = peskin3(r - j);
      s0 += f, s1 += (r - j) * f, sq += f * f, t0 += g, t1 += (r - j) * g;
      if (j % 2 == 0) even += f;
    }
    EXPECT_NEAR(s0, 1, 1e-14);
    EXPECT_NEAR(s1, 0, 1e-14);
    EXPECT_NEAR(even, 0.5, 1e-14);
    EXPECT_NEAR(sq, 3.0 / 8, 1e-14);
    EXPECT_NEAR(t0, 1, 1e-14);
    EXPECT_NEAR(t1, 0, 1e-14);
  }
  EXPECT_EQ(peskin4(2.0), 0.0);
  EXPECT_EQ(peskin3(1.5), 0.0);
}

TEST(Transfer, SpreadingConservesForceAndTorque) {
  const Lattice L = test_lattice();
  const auto X = random_points(50, 1.5, 3);
  std::vector<double> F(X.size());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> d(-1, 1);
  for (auto& f : F) f = d(rng);
  std::vector<double> field(static_cast<std::size_t>(L.size()), 0.0);
  spread(L, Kernel::peskin4, X, F, field.data());
  // Total force and the first moment along y (no wrap in y): sum f h^3 = sum F, sum y f h^3 = sum Y F.
  double total = 0, moment = 0, ref_total = 0, ref_moment = 0;
  for (int j = 0; j < L.y.n; ++j)
    for (int i = 0; i < L.x.n; ++i)
      for (int k = 0; k < L.z.n; ++k) {
        const double f = field[L.index(j, i, k)] * L.cell_volume();
        total += f;
        moment += (L.y.origin + j * L.y.h) * f;
      }
  for (std::size_t p = 0; p < X.size(); ++p) ref_total += F[p], ref_moment += X[p].y * F[p];
  EXPECT_NEAR(total, ref_total, 1e-12);
  EXPECT_NEAR(moment, ref_moment, 1e-12);
}

TEST(Transfer, SpreadAndInterpolateAreAdjoint) {
  const Lattice L = test_lattice(12, 3.0);
  const auto X = random_points(40, 1.2, 7);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> d(-1, 1);
  std::vector<double> F(X.size()), u(static_cast<std::size_t>(L.size())), f(u.size(), 0.0), U;
  for (auto& x : F) x = d(rng);
  for (auto& x : u) x = d(rng);
  spread(L, Kernel::peskin4, X, F, f.data());
  interpolate(L, Kernel::peskin4, u.data(), X, U);
  double grid = 0, markers = 0;
  for (std::size_t i = 0; i < u.size(); ++i) grid += f[i] * u[i] * L.cell_volume();
  for (std::size_t p = 0; p < X.size(); ++p) markers += F[p] * U[p];
  EXPECT_NEAR(grid, markers, 1e-12 * std::abs(markers));
}

TEST(Transfer, LinearFieldsInterpolateExactlyAcrossThePeriodicSeam) {
  // u = a + b y + c sin-free linear in y (x and z periodic: constant there).
  const Lattice L = test_lattice();
  std::vector<double> u(static_cast<std::size_t>(L.size()));
  for (int j = 0; j < L.y.n; ++j)
    for (int i = 0; i < L.x.n; ++i)
      for (int k = 0; k < L.z.n; ++k) u[L.index(j, i, k)] = 0.3 + 1.7 * (L.y.origin + j * L.y.h);
  const std::vector<Vec3> X{{1.99, 0.1, -1.99}, {-2.0, -0.7, 1.3}, {0.0, 0.9, 0.0}};  // near the seam in x and z
  std::vector<double> U;
  for (Kernel k : {Kernel::peskin4, Kernel::peskin3}) {
    interpolate(L, k, u.data(), X, U);
    for (std::size_t p = 0; p < X.size(); ++p) EXPECT_NEAR(U[p], 0.3 + 1.7 * X[p].y, 1e-13);
  }
}

TEST(Transfer, RefusesToReachThroughAWall) {
  const Lattice L = test_lattice();  // h = 0.25, walls at y = +-2, first node at -1.875
  std::vector<double> out, field(static_cast<std::size_t>(L.size()), 0.0);
  EXPECT_NO_THROW(interpolate(L, Kernel::peskin4, field.data(), {{0, -2 + 1.5 * 0.25, 0}}, out));
  try {
    spread(L, Kernel::peskin4, {{0, 0, 0}, {0, 1.9, 0}}, {1.0, 1.0}, field.data(), "capsule 0 control point");
    FAIL() << "no error";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("capsule 0 control point 1 at y = 1.9"), std::string::npos) << e.what();
  }
}

TEST(Transfer, BitwiseIdenticalForAnyThreadCount) {
  const Lattice L = test_lattice(24, 4.0);
  const auto X = random_points(2000, 1.6, 11);
  std::vector<double> F(X.size(), 0.37), one(static_cast<std::size_t>(L.size()), 0.0), two = one;
  omp_set_num_threads(1);
  spread(L, Kernel::peskin4, X, F, one.data());
  omp_set_num_threads(2);
  spread(L, Kernel::peskin4, X, F, two.data());
  EXPECT_EQ(std::memcmp(one.data(), two.data(), one.size() * sizeof(double)), 0);
}
