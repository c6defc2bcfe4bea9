// The velocity correction of the immersed boundary (ib/velocity_correction.hpp) at the coupling
// layer: spread, Stokes solve, interpolate, as the step does. Catches: the kink's deficit not
// being (M h / 2 mu) f_t (the theory the correction rests on), a correction that misses it or
// acts on the normal force (which moves no fluid and must move no marker), kernel constants that
// are not the kernel's, and a sphere's shape-mode mobilities that do not converge faster with the
// correction than the first order they have without it.
#include "capsflow/ib/velocity_correction.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "capsflow/fluid/stokes.hpp"
#include "capsflow/ib/kernels.hpp"
#include "capsflow/ib/marker_transfer.hpp"
#include "capsflow/sim/face_lattices.hpp"
#include "capsflow/sim/sphere_mobility.hpp"
#include "capsflow/sim/marker_velocity.hpp"

using namespace capsflow;

namespace {

// sum_j (j - r)^2 phi(j - r), averaged over r in [0, 1).
double mean_second_moment(ib::Kernel k) {
  const int shifts = 4000;
  double s = 0;
  for (int q = 0; q < shifts; ++q) {
    const double r = (q + 0.5) / shifts;
    for (int j = -3; j <= 4; ++j) s += (j - r) * (j - r) * ib::kernel_value(k, j - r);
  }
  return s / shifts;
}

// The velocity at a flat periodic sheet y = y0 carrying the uniform force density f [force per
// area], walls at rest at y = +-Ly/2: the interpolated one, plain or corrected.
struct Sheet {
  fluid::Grid grid{16, 32, 16, 2.0, 4.0, 2.0};
  double y0 = 0.3371;
  std::vector<Vec3> x, F, normals;
  explicit Sheet(const Vec3& f) {
    const int m = 32;  // markers per side: h / 2 apart
    const double area = grid.lx * grid.lz / (m * m);
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b) {
        x.push_back({-1.0 + (a + 0.25) * grid.lx / m, y0, -1.0 + (b + 0.6) * grid.lz / m});
        F.push_back(area * f);
        normals.push_back({0, 1, 0});
      }
  }
  Vec3 mean_velocity(ib::Kernel kernel, bool correct) const {
    fluid::StokesSolver stokes(grid, fluid::StokesCoefficients{0.0, 1.0}, 1, fluid::Planning::estimate);
    ib::Lattice lat[3];
    sim::make_face_lattices(grid, lat);
    ib::MarkerTransfer transfer({lat[0], lat[1], lat[2]}, kernel);
    transfer.locate({&x}, {"sheet marker"});
    fluid::StaggeredVector force(grid), u(grid);
    fluid::RealArray p(grid.size(fluid::Location::centre));
    transfer.spread({&F}, {force.x.data(), force.y.data() + grid.plane(), force.z.data()});
    stokes.solve_perturbation(force, u, p);
    // The step's own path (sim/marker_velocity.hpp): full when corrected.
    sim::MarkerVelocity velocity(grid, kernel, correct ? config::VelocityCorrectionChoice::full : config::VelocityCorrectionChoice::none);
    const std::vector<std::vector<Vec3>> normal_sets{normals};
    std::vector<Vec3> U(x.size());
    velocity.spread_tangential(transfer, normal_sets, {&F});
    velocity.interpolate(transfer, u, 0.0, 0.0, normal_sets, {1.0}, {&U});
    Vec3 mean{0, 0, 0};
    for (const Vec3& w : U) mean += w / static_cast<double>(U.size());
    return mean;
  }
  // The sharp sheet's velocity per unit tangential force: u(y0) = (Ly/2 - y0)(Ly/2 + y0) / (mu Ly).
  double exact() const { return (0.5 * grid.ly - y0) * (0.5 * grid.ly + y0) / grid.ly; }
  // M for this sheet: the mean |j - j'| h between two points weighted by the kernel at y0 on the
  // u-lattice (y at cell centres), in units of h.
  double kink_moment(ib::Kernel k) const {
    const double r = (y0 + 0.5 * grid.ly) / grid.hy - 0.5;
    const int j0 = static_cast<int>(std::floor(r));
    double M = 0;
    for (int a = j0 - 3; a <= j0 + 4; ++a)
      for (int b = j0 - 3; b <= j0 + 4; ++b) M += ib::kernel_value(k, a - r) * ib::kernel_value(k, b - r) * std::abs(a - b);
    return M;
  }
};

// M / 2C of a sheet with unit normal n, averaged over grid shifts: M = E|n.(x - X) - s'| and
// C = E[Phi_n(n.(x - X))], x a grid node weighted by the kernel at the marker X, s' the normal offset
// of a node weighted by the spread sheet (the density Phi_n of n.xi, xi with phi per axis).
double kink_ratio(ib::Kernel k, const Vec3& n) {
  const double ds = 0.01, span = 6.0;
  const int m = static_cast<int>(2 * span / ds) + 1;
  std::vector<double> density(m, 0.0), next(m);
  bool first = true;
  for (double c : {n.x, n.y, n.z}) {  // the density of the sum of c * xi_axis, one axis at a time
    std::vector<double> axis(m);
    for (int q = 0; q < m; ++q) axis[q] = ib::kernel_value(k, (-span + q * ds) / c) / c;
    if (first) {
      density = axis;
      first = false;
      continue;
    }
    for (int q = 0; q < m; ++q) {
      double sum = 0;
      for (int r = std::max(0, q - m / 2); r < std::min(m, q + m / 2 + 1); ++r) sum += density[r] * axis[q - r + m / 2];
      next[q] = sum * ds;
    }
    density.swap(next);
  }
  auto phi_n = [&](double s) {
    const double q = (s + span) / ds;
    const int q0 = static_cast<int>(std::floor(q));
    if (q0 < 0 || q0 + 1 >= m) return 0.0;
    return density[q0] + (q - q0) * (density[q0 + 1] - density[q0]);
  };
  const int shifts = 4;
  double M = 0, C = 0;
  for (int a = 0; a < shifts; ++a)
    for (int b = 0; b < shifts; ++b)
      for (int c = 0; c < shifts; ++c) {
        const Vec3 r{(a + 0.31) / shifts, (b + 0.57) / shifts, (c + 0.13) / shifts};
        for (int i = -2; i <= 3; ++i)
          for (int j = -2; j <= 3; ++j)
            for (int l = -2; l <= 3; ++l) {
              const double w = ib::kernel_value(k, i - r.x) * ib::kernel_value(k, j - r.y) * ib::kernel_value(k, l - r.z);
              if (w == 0) continue;
              const double s = n.x * (i - r.x) + n.y * (j - r.y) + n.z * (l - r.z);
              double mean_distance = 0;
              for (int q = 0; q < m; ++q) mean_distance += density[q] * std::abs(s - (-span + q * ds)) * ds;
              M += w * mean_distance;
              C += w * phi_n(s);
            }
      }
  return M / (2 * C);
}

}  // namespace

TEST(VelocityCorrection, KinkCoefficientsAreTheKernelsDirectionAverage) {
  // Eight oblique directions (the table averages random ones; a grid-aligned sheet is 6-13 % below).
  const std::vector<Vec3> directions{{1, 1, 1}, {1, 2, 3}, {3, 1, 2}, {2, 3, 1}, {1, 1, 3}, {3, 3, 1}, {1, 3, 2}, {2, 2, 1}};
  for (const auto& spec : ib::kernel_table) {
    double mean = 0;
    for (const Vec3& d : directions) mean += kink_ratio(spec.kernel, normalized(d)) / static_cast<double>(directions.size());
    EXPECT_NEAR(mean - spec.second_moment, spec.kink_coefficient, 0.015 * (spec.kink_coefficient + spec.second_moment))
        << spec.name;
  }
}

TEST(VelocityCorrection, TheKinkTermIsTangentialScalesWithTheNormalSpacingAndTheViscosity) {
  // One marker, normal along (0, 0.6, 0.8) on an anisotropic grid: h_n^2 = 0.36 hy^2 + 0.64 hz^2.
  const Vec3 n{0.0, 0.6, 0.8}, g{2.0, 1.0, -0.5};
  const std::array<double, 3> h{0.3, 0.2, 0.1};
  std::vector<Vec3> U{{0.1, 0.2, 0.3}};
  ib::add_kink_term(0.5, h, ib::kink_viscosity(3.0), std::vector<Vec3>{n}, std::vector<Vec3>{g}, U);
  const double hn2 = 0.36 * 0.04 + 0.64 * 0.01, mu_bar = 2.0;
  const Vec3 gt = g - dot(g, n) * n;
  const Vec3 expected = Vec3{0.1, 0.2, 0.3} + (0.5 * hn2 / mu_bar) * gt;
  EXPECT_NEAR(U[0].x, expected.x, 1e-15);
  EXPECT_NEAR(U[0].y, expected.y, 1e-15);
  EXPECT_NEAR(U[0].z, expected.z, 1e-15);
  EXPECT_NEAR(dot(U[0] - Vec3{0.1, 0.2, 0.3}, n), 0.0, 1e-15);  // nothing along the normal
  EXPECT_DOUBLE_EQ(ib::kink_viscosity(1.0), 1.0);
}

TEST(VelocityCorrection, TheTangentialForceDensityOfANormalForceIsZero) {
  // Each marker's force is projected before the spread: a sheet pushed along its normal gives g = 0
  // exactly (spreading F and projecting only afterwards would leave C f_n / h along n).
  const Sheet sheet(Vec3{0.3, 2.0, -0.4});
  ib::Lattice lat[3];
  sim::make_face_lattices(sheet.grid, lat);
  ib::MarkerTransfer transfer({lat[0], lat[1], lat[2]}, ib::Kernel::peskin4);
  transfer.locate({&sheet.x}, {"sheet marker"});
  sim::MarkerVelocity velocity(sheet.grid, ib::Kernel::peskin4, config::VelocityCorrectionChoice::full);
  velocity.spread_tangential(transfer, {sheet.normals}, {&sheet.F});
  const std::vector<Vec3>& g = velocity.tangential_density()[0];
  const double C = 0.375 / sheet.grid.hy;  // J S F = C f / h for a grid-aligned sheet
  for (const Vec3& v : g) {
    EXPECT_NEAR(v.y, 0.0, 1e-12);
    EXPECT_NEAR(v.x, C * 0.3, 0.02 * C * 0.3);  // the tangential part comes through
    EXPECT_NEAR(v.z, -C * 0.4, 0.02 * C * 0.4);
  }
}

TEST(VelocityCorrection, KernelSecondMomentsAreTheTables) {
  for (const auto& spec : ib::kernel_table) EXPECT_NEAR(mean_second_moment(spec.kernel), spec.second_moment, 5e-4) << spec.name;
}

TEST(VelocityCorrection, PlainInterpolationLagsAFlatSheetByTheKinkAndTheCorrectionRemovesIt) {
  const Vec3 f{1.0, 0.0, 0.5};
  const Sheet sheet(f);
  for (const auto& spec : ib::kernel_table) {
    const double h = sheet.grid.hy, exact = sheet.exact();
    const Vec3 plain = sheet.mean_velocity(spec.kernel, false), corrected = sheet.mean_velocity(spec.kernel, true);
    // The deficit of the plain interpolation is the tent averaged over the two kernels (J1 of the header).
    const double deficit = exact - plain.x / f.x, predicted = 0.5 * sheet.kink_moment(spec.kernel) * h;
    EXPECT_NEAR(deficit / predicted, 1.0, 0.02) << spec.name << ": deficit " << deficit << ", predicted " << predicted;
    EXPECT_NEAR(plain.z / f.z, plain.x / f.x, 1e-12) << spec.name;
    // With the correction, what is left is the spread of M / 2C over directions: the table's
    // constants are averages over directions, and a grid-aligned sheet has the smallest M (by 6 %
    // for peskin4, 13 % for peskin3), so it is over-corrected by about that much.
    const double left = exact - corrected.x / f.x;
    EXPECT_LT(left, 0.0) << spec.name;
    EXPECT_LT(std::abs(left), (spec.kernel == ib::Kernel::peskin4 ? 0.09 : 0.16) * deficit) << spec.name << ": plain " << plain.x << ", corrected " << corrected.x
                                             << ", exact " << exact;
    EXPECT_NEAR(corrected.z / f.z, corrected.x / f.x, 1e-12) << spec.name;
    EXPECT_NEAR(plain.y, 0.0, 1e-12);
    EXPECT_NEAR(corrected.y, 0.0, 1e-12);
  }
}

TEST(VelocityCorrection, ANormalForceOnAFlatSheetMovesNoMarker) {
  const Sheet sheet(Vec3{0.0, 2.0, 0.0});  // balanced by the pressure jump: no flow
  for (const auto& spec : ib::kernel_table)
    for (bool correct : {false, true}) {
      const Vec3 U = sheet.mean_velocity(spec.kernel, correct);
      EXPECT_LT(norm(U), 1e-12) << spec.name << (correct ? " corrected" : " plain");
    }
}

TEST(VelocityCorrection, TheSphereShapeModesConvergeWithTheCorrectionAndNotWithout) {
  // bench/ib_mobility gives the whole sequence (docs/coupling.md); here h = a/4.8 against a/9.6.
  for (const auto& spec : ib::kernel_table) {
    const sim::SphereMobility coarse = sim::sphere_mobility(48, 10.0, 4, spec.kernel);
    const sim::SphereMobility fine = sim::sphere_mobility(96, 10.0, 4, spec.kernel);
    const auto change = [](double a, double b) { return std::abs(a / b - 1.0); };
    EXPECT_LT(change(coarse.normal_corrected, fine.normal_corrected), 0.025) << spec.name;
    EXPECT_LT(change(coarse.tangential_corrected, fine.tangential_corrected), 0.025) << spec.name;
    EXPECT_GT(change(coarse.normal, fine.normal), 0.05) << spec.name;
    EXPECT_GT(change(coarse.tangential, fine.tangential), 0.15) << spec.name;
    // The corrected ones lie above the plain ones (which are still 5 % and 25 % low at 96^3).
    EXPECT_GT(fine.normal_corrected, fine.normal) << spec.name;
    EXPECT_GT(fine.tangential_corrected, fine.tangential) << spec.name;
  }
}
