// Catches: a wrong per-mode Stokes system (dense solve of the discrete equations of one mode built
// straight from the stencils, compared with the banded path), wrong modified wavenumbers or FFT
// normalisation (physical-space momentum residual and divergence not at round-off), a wrong wall
// condition or mean mode (pure shear, discrete Poiseuille), and loss of second-order accuracy
// (manufactured solution on three grids).
#include "capsflow/fluid/stokes.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <random>

#include "capsflow/core/error.hpp"
#include "capsflow/fluid/operators.hpp"
#include "manufactured.hpp"

using namespace capsflow;
using namespace capsflow::fluid;
using capsflow::fluid::test::max_abs;

namespace {

StaggeredVector random_force(const Grid& g, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-1, 1);
  StaggeredVector f(g);
  for (auto* a : {&f.x, &f.y, &f.z})
    for (auto& v : *a) v = d(rng);
  return f;
}

// Max over the faces of |alpha u' - beta Lap u' + grad p - f| (interior y-faces for v).
double momentum_residual(const Grid& g, StokesCoefficients c, const StaggeredVector& u, const RealArray& p,
                         const StaggeredVector& f, double ub, double ut) {
  StaggeredVector lap(g), grad(g);
  laplacian(g, u, ub, ut, lap);
  gradient(g, p, grad);
  double m = 0;
  for (int j = 0; j <= g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      for (int k = 0; k < g.nz; ++k) {
        const std::size_t q = g.index(j, i, k);
        if (j < g.ny) {
          const double up = u.x[q] - (ub == 0 && ut == 0 ? 0.0 : g.y(Location::x_face, j));
          m = std::max(m, std::abs(c.alpha * up - c.beta * lap.x[q] + grad.x[q] - f.x[q]));
          m = std::max(m, std::abs(c.alpha * u.z[q] - c.beta * lap.z[q] + grad.z[q] - f.z[q]));
        }
        if (j > 0 && j < g.ny) m = std::max(m, std::abs(c.alpha * u.y[q] - c.beta * lap.y[q] + grad.y[q] - f.y[q]));
      }
  return m;
}

}  // namespace

// The discrete equations of one Fourier mode, assembled as a dense complex matrix from the stencils
// (shift by one cell = e^{+-i theta}), unknowns [u_0..u_{n-1}, w_0..w_{n-1}, v_1..v_{n-1}, p_0..p_{n-1}].
TEST(StokesSolver, EachModeMatchesADenseSolveOfTheDiscreteEquations) {
  const Grid g(12, 10, 8, 3.0, 2.0, 1.5);
  double worst = 0;
  for (StokesCoefficients c : {StokesCoefficients{0.0, 1.0}, StokesCoefficients{0.7, 0.3}}) {
    StokesSolver s(g, c, 1, Planning::estimate);
    const StaggeredVector f = random_force(g, 7);
    StaggeredVector u(g);
    RealArray p(g.size(Location::centre));
    s.solve_perturbation(f, u, p);
    const int nzh = g.nz / 2 + 1;
    const std::size_t M = static_cast<std::size_t>(g.nx) * nzh;
    PlaneFft fc(g.nx, g.nz, g.ny, 1, Planning::estimate), fv(g.nx, g.nz, g.ny + 1, 1, Planning::estimate);
    SpectralArray Fx(M * g.ny), Fy(M * (g.ny + 1)), Fz(M * g.ny), Ux(M * g.ny), Uy(M * (g.ny + 1)), Uz(M * g.ny),
        P(M * g.ny);
    fc.forward(f.x.data(), Fx.data());
    fv.forward(f.y.data(), Fy.data());
    fc.forward(f.z.data(), Fz.data());
    fc.forward(u.x.data(), Ux.data());
    fv.forward(u.y.data(), Uy.data());
    fc.forward(u.z.data(), Uz.data());
    fc.forward(p.data(), P.data());
    const int n = g.ny, N = 4 * n - 1;
    const Complex I(0, 1);
    for (auto [ix, kz] : {std::pair{1, 0}, {0, 2}, {3, 2}, {6, 4}, {11, 4}, {7, 1}}) {
      const std::size_t q = static_cast<std::size_t>(ix) * nzh + kz;
      const double tx = 2 * std::numbers::pi * ix / g.nx, tz = 2 * std::numbers::pi * kz / g.nz;
      const Complex ex = std::exp(I * tx), ez = std::exp(I * tz);
      const Complex lap_h = (ex - 2.0 + 1.0 / ex) / (g.hx * g.hx) + (ez - 2.0 + 1.0 / ez) / (g.hz * g.hz);
      const Complex grx = (1.0 - 1.0 / ex) / g.hx, grz = (1.0 - 1.0 / ez) / g.hz;  // p_i - p_{i-1}
      const Complex dvx = (ex - 1.0) / g.hx, dvz = (ez - 1.0) / g.hz;              // u_{i+1} - u_i
      Eigen::MatrixXcd A = Eigen::MatrixXcd::Zero(N, N);
      Eigen::VectorXcd b = Eigen::VectorXcd::Zero(N);
      const int U0 = 0, W0 = n, V0 = 2 * n - 1, P0 = 3 * n - 1;  // v_j at V0 + j (j = 1..n-1)
      const double iy2 = 1 / (g.hy * g.hy);
      for (int cc = 0; cc < n; ++cc) {
        for (int comp : {U0, W0}) {  // x and z momentum at centre level cc
          const int row = comp + cc;
          A(row, comp + cc) += c.alpha - c.beta * lap_h + 2 * c.beta * iy2;
          if (cc > 0) A(row, comp + cc - 1) += -c.beta * iy2; else A(row, comp + cc) += c.beta * iy2;  // ghost -u_0
          if (cc + 1 < n) A(row, comp + cc + 1) += -c.beta * iy2; else A(row, comp + cc) += c.beta * iy2;
          A(row, P0 + cc) += comp == U0 ? grx : grz;
          b(row) = comp == U0 ? Fx[cc * M + q] : Fz[cc * M + q];
        }
        // continuity at centre cc: dvx u + dvz w + (v_{cc+1} - v_cc)/hy
        const int row = P0 + cc;
        A(row, U0 + cc) = dvx;
        A(row, W0 + cc) = dvz;
        if (cc + 1 <= n - 1) A(row, V0 + cc + 1) += 1 / g.hy;
        if (cc >= 1) A(row, V0 + cc) += -1 / g.hy;
      }
      for (int j = 1; j < n; ++j) {  // y momentum on interior face j
        const int row = V0 + j;
        A(row, V0 + j) += c.alpha - c.beta * lap_h + 2 * c.beta * iy2;
        if (j - 1 >= 1) A(row, V0 + j - 1) += -c.beta * iy2;
        if (j + 1 <= n - 1) A(row, V0 + j + 1) += -c.beta * iy2;
        A(row, P0 + j) += 1 / g.hy;
        A(row, P0 + j - 1) += -1 / g.hy;
        b(row) = Fy[j * M + q];
      }
      const Eigen::VectorXcd x = A.fullPivLu().solve(b);
      ASSERT_LT((A * x - b).norm(), 1e-10 * b.norm()) << "dense solve failed";
      double scale = x.cwiseAbs().maxCoeff(), err = 0;
      for (int cc = 0; cc < n; ++cc) {
        err = std::max({err, std::abs(x(U0 + cc) - Ux[cc * M + q]), std::abs(x(W0 + cc) - Uz[cc * M + q]),
                        std::abs(x(P0 + cc) - P[cc * M + q])});
        if (cc >= 1) err = std::max(err, std::abs(x(V0 + cc) - Uy[cc * M + q]));
      }
      EXPECT_LT(err, 1e-12 * scale) << "alpha " << c.alpha << " mode (" << ix << "," << kz << ") err " << err;
      worst = std::max(worst, err / scale);
    }
  }
  std::printf("banded vs dense per-mode solve: max relative difference %.1e\n", worst);
}

TEST(StokesSolver, DiscreteMomentumAndContinuityHoldToRoundOff) {
  for (const Grid& g : {Grid(24, 18, 20, 4.0, 2.0, 3.0), Grid(15, 9, 7, 3.0, 1.0, 2.0), Grid(6, 2, 5, 1.0, 1.0, 1.0)})
  for (StokesCoefficients c : {StokesCoefficients{0.0, 1.0}, StokesCoefficients{50.0, 0.5}}) {
    StokesSolver s(g, c, 2, Planning::estimate);
    const StaggeredVector f = random_force(g, 11);
    StaggeredVector u(g);
    RealArray p(g.size(Location::centre));
    s.solve_perturbation(f, u, p);
    const double res = momentum_residual(g, c, u, p, f, 0.0, 0.0);
    const double div = max_abs_divergence(g, u);
    const double umax = std::max({max_abs(u.x), max_abs(u.y), max_abs(u.z)});
    std::printf("%dx%dx%d alpha %g: momentum residual %.2e (max|f| 1), max|div| %.2e (max|u|/h %.2e)\n", g.nx, g.ny,
                g.nz, c.alpha, res, div, umax / g.hz);
    EXPECT_LT(res, 1e-11);
    EXPECT_LT(div, 1e-13 * umax / g.hz);
    EXPECT_GT(umax, 1e-3);  // a non-trivial answer
  }
}

TEST(StokesSolver, PureShearIsReproducedExactly) {
  const Grid g(16, 12, 10, 3.0, 2.5, 2.0);
  StokesSolver s(g, {0.0, 1.0}, 2, Planning::estimate);
  FlowField out(g);
  s.solve(StaggeredVector(g), out);
  double err = 0;
  for (int j = 0; j < g.ny; ++j)
    for (std::size_t q = 0; q < g.plane(); ++q)
      err = std::max(err, std::abs(out.u.x[g.index(j, 0, 0) + q] - g.y(Location::x_face, j)));
  EXPECT_LT(err, 1e-15);
  EXPECT_EQ(max_abs(out.u.y), 0.0);
  EXPECT_EQ(max_abs(out.u.z), 0.0);
  EXPECT_EQ(max_abs(out.p), 0.0);
}

// Uniform body force (G_x, 0, G_z): the discrete solution is the parabola shifted by G h^2/8 (the
// ghost-cell wall condition), exactly; pressure stays zero, v = 0.
TEST(StokesSolver, PoiseuilleFromAUniformBodyForce) {
  const Grid g(8, 20, 6, 2.0, 2.0, 1.0);
  StokesSolver s(g, {0.0, 1.0}, 1, Planning::estimate);
  StaggeredVector f(g);
  const double gx = 2.0, gz = -1.0;
  std::fill(f.x.begin(), f.x.end(), gx);
  std::fill(f.z.begin(), f.z.end(), gz);
  FlowField out(g);
  s.solve(f, out);
  const double h2 = g.hy * g.hy, l2 = g.ly * g.ly / 4;
  double eu = 0, ew = 0, eparab = 0;
  for (int j = 0; j < g.ny; ++j) {
    const double y = g.y(Location::x_face, j), par = 0.5 * (l2 - y * y);
    for (std::size_t q = 0; q < g.plane(); ++q) {
      eu = std::max(eu, std::abs(out.u.x[g.index(j, 0, 0) + q] - (y + gx * (par + h2 / 8))));
      ew = std::max(ew, std::abs(out.u.z[g.index(j, 0, 0) + q] - gz * (par + h2 / 8)));
      eparab = std::max(eparab, std::abs(out.u.x[g.index(j, 0, 0) + q] - (y + gx * par)));
    }
  }
  std::printf("Poiseuille: error vs shifted parabola %.2e, vs parabola %.2e (= G h^2/8 = %.2e)\n", eu, eparab,
              gx * h2 / 8);
  EXPECT_LT(eu, 1e-13);
  EXPECT_LT(ew, 1e-13);
  EXPECT_LT(max_abs(out.u.y), 1e-14);
  EXPECT_LT(max_abs(out.p), 1e-13);
  EXPECT_LT(max_abs_divergence(g, out.u), 1e-12);
}

TEST(StokesSolver, ManufacturedSolutionConvergesAtSecondOrder) {
  const test::Manufactured ms{3.0, 2.0, 2.0, 0.0};
  double eu_prev = 0, ep_prev = 0;
  for (int r : {1, 2, 4, 8}) {
    const Grid g(12 * r, 16 * r, 10 * r, ms.lx, ms.ly, ms.lz);
    StokesSolver s(g, {0.0, 1.0}, 2, Planning::estimate);
    FlowField out(g);
    s.solve(ms.force(g, 0.0, 0.0, 1.0), out);
    const FlowField ex = ms.exact(g, 0.0);
    const double eu = test::velocity_error(out.u, ex.u), ep = test::pressure_error(out.p, ex.p);
    const double div = max_abs_divergence(g, out.u);
    if (r == 1) {
      std::printf("Stokes MMS %dx%dx%d: |e_u| %.3e |e_p| %.3e max|div| %.1e\n", g.nx, g.ny, g.nz, eu, ep, div);
    } else {
      const double ou = std::log2(eu_prev / eu), op = std::log2(ep_prev / ep);
      std::printf("Stokes MMS %dx%dx%d: |e_u| %.3e (order %.2f) |e_p| %.3e (order %.2f) max|div| %.1e\n", g.nx, g.ny,
                  g.nz, eu, ou, ep, op, div);
      EXPECT_GE(ou, 1.8);
      // The pressure (max norm) is pre-asymptotic on the coarsest pair (order 1.44 from 12x16x10);
      // it is asserted from the second pair on (measured 1.81, 1.92).
      if (r >= 4) {
        EXPECT_GE(op, 1.8);
      }
    }
    EXPECT_LT(div, 1e-11);
    eu_prev = eu;
    ep_prev = ep;
  }
}

TEST(StokesSolver, RepeatedSolvesAreBitwiseIdentical) {
  const Grid g(20, 12, 14, 2.0, 2.0, 2.0);
  StokesSolver s(g, {0.0, 1.0}, 2, Planning::estimate);
  const StaggeredVector f = random_force(g, 5);
  FlowField a(g), b(g);
  s.solve(f, a);
  s.solve(f, b);
  EXPECT_EQ(a.u.x, b.u.x);
  EXPECT_EQ(a.u.y, b.u.y);
  EXPECT_EQ(a.u.z, b.u.z);
  EXPECT_EQ(a.p, b.p);
}

TEST(StokesSolver, RejectsInvalidCoefficients) {
  const Grid g(4, 4, 4, 1.0, 1.0, 1.0);
  EXPECT_THROW(StokesSolver(g, {0.0, 0.0}, 1, Planning::estimate), ConfigError);
  EXPECT_THROW(StokesSolver(g, {-1.0, 1.0}, 1, Planning::estimate), ConfigError);
  StokesSolver s(g, {1.0, 1.0}, 1, Planning::estimate);
  FlowField out(g);
  EXPECT_THROW(s.solve(StaggeredVector(g), out), UnsupportedError);
}
