// Catches: a wrong variable-viscosity stress divergence (must reduce to mu Lap_h on divergence-free
// fields for constant mu; must give the exact piecewise-linear layered shear flow), a GMRES that
// does not converge or converges to the wrong answer (manufactured solution with smooth mu(x,y,z)
// converging at second order, for lambda = 0.1, 2, 10), a missing base-shear term (layered flow),
// wrong edge averaging of the indicator, and a non-converged solve that does not throw. At
// lambda = 0.1 and 10 the order (>= 1.8) and the error (< 0.035, measured <= 0.028) on the finer of
// two grids (mutation tried by hand: the x-z edge viscosity taken one cell off in z in
// viscous_stress_divergence gives orders 0.10 / 0.54 / 0.11 and fails it).
#include "capsflow/fluid/viscosity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "capsflow/core/error.hpp"
#include "capsflow/fluid/operators.hpp"
#include "manufactured.hpp"

using namespace capsflow;
using namespace capsflow::fluid;
using test::max_abs;

using test::SmoothViscosity;

namespace {

// f = -Div[mu (Grad u + Grad u^T)] + Grad p for the manufactured total flow (steady Stokes).
StaggeredVector variable_force(const test::Manufactured& ms, const SmoothViscosity& sv, const Grid& g) {
  StaggeredVector f(g);
  test::VariableForcing(ms, sv, g, 0.0).at(0.0, f);
  return f;
}

}  // namespace

TEST(ViscosityField, IndicatorIsAveragedToTheEdges) {
  const Grid g(4, 3, 4, 1.0, 1.0, 1.0);
  RealArray ind(g.size(Location::centre), 0.0);
  ind[g.index(0, 1, 2)] = 1.0;  // one cell at the bottom wall
  const auto mu = ViscosityField::from_indicator(g, ind, 5.0);
  EXPECT_DOUBLE_EQ(mu.centre[g.index(0, 1, 2)], 5.0);
  EXPECT_DOUBLE_EQ(mu.xy[g.index(0, 1, 2)], 3.0);   // wall edge: 2 centres (1 and 5)
  EXPECT_DOUBLE_EQ(mu.xy[g.index(1, 2, 2)], 2.0);   // interior edge: 4 centres
  EXPECT_DOUBLE_EQ(mu.xz[g.index(0, 2, 3)], 2.0);
  EXPECT_DOUBLE_EQ(mu.yz[g.index(0, 1, 2)], 3.0);
  EXPECT_DOUBLE_EQ(mu.xy[g.index(2, 1, 2)], 1.0);   // not touching the cell
  EXPECT_DOUBLE_EQ(mu.max(), 5.0);
  EXPECT_DOUBLE_EQ(mu.min(), 1.0);
}

TEST(ViscousStress, ConstantViscosityGivesMuLaplacianOnDivergenceFreeFields) {
  const Grid g(12, 10, 8, 2.0, 2.0, 1.5);
  StokesSolver s(g, {0.0, 1.0}, 1, Planning::estimate);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> d(-1, 1);
  StaggeredVector f(g);
  for (auto* a : {&f.x, &f.y, &f.z})
    for (auto& v : *a) v = d(rng);
  FlowField out(g);
  s.solve(f, out);  // divergence-free, walls moving
  ViscosityField mu(g);
  for (auto* a : {&mu.centre, &mu.xy, &mu.xz, &mu.yz}) std::fill(a->begin(), a->end(), 3.0);
  StaggeredVector vs(g), lap(g);
  const BaseFlow shear = BaseFlow::shear();
  viscous_stress_divergence(g, mu, out.u, shear.u_bottom(g.ly), shear.u_top(g.ly), vs);
  laplacian(g, out.u, shear.u_bottom(g.ly), shear.u_top(g.ly), lap);
  double err = 0;
  for (auto [a, b] : {std::pair{&vs.x, &lap.x}, {&vs.y, &lap.y}, {&vs.z, &lap.z}})
    for (std::size_t q = 0; q < a->size(); ++q) err = std::max(err, std::abs((*a)[q] - 3.0 * (*b)[q]));
  EXPECT_LT(err, 1e-11 * max_abs(lap.x));
  EXPECT_GT(max_abs(lap.y), 1e-3);
}

// mu = 1 below y_c, lambda above (interface on a cell-centre level): constant shear stress tau,
// u piecewise linear; the discrete solution is exact.
TEST(VariableViscositySolver, LayeredViscosityGivesTheExactPiecewiseLinearShear) {
  const Grid g(8, 24, 6, 2.0, 2.0, 1.5);
  const int jc = 15;
  const double yc = g.y(Location::centre, jc);
  for (double lambda : {0.1, 2.0, 10.0}) {
    const auto mu = ViscosityField::from_function(g, [&](double, double y, double) { return y > yc ? lambda : 1.0; });
    const double mu0 = preconditioner_viscosity(mu.min(), mu.max());
    VariableViscositySolver vs(g, 0.0, 1.0, mu0, {1e-12, 300, 30}, 1, Planning::estimate);
    FlowField out(g);
    const KrylovReport rep = vs.solve(mu, StaggeredVector(g), out);
    const double tau = 2.0 / ((yc + 1) + (1 - yc) / lambda);
    double err = 0;
    for (int j = 0; j < g.ny; ++j) {
      const double y = g.y(Location::x_face, j);
      const double ex = y <= yc ? -1 + tau * (y + 1) : 1 - tau / lambda * (1 - y);
      for (std::size_t q = 0; q < g.plane(); ++q) err = std::max(err, std::abs(out.u.x[g.index(j, 0, 0) + q] - ex));
    }
    std::printf("layered lambda=%g: %d GMRES iterations (mu0 %.3f), max error %.2e, max|div| %.1e\n", lambda,
                rep.iterations, mu0, err, max_abs_divergence(g, out.u));
    EXPECT_LT(err, 1e-9);
    EXPECT_LT(max_abs(out.u.y), 1e-9);
    EXPECT_LT(max_abs_divergence(g, out.u), 1e-12);
  }
}

TEST(VariableViscositySolver, ConstantViscosityReproducesTheStokesSolver) {
  const Grid g(12, 10, 8, 2.0, 2.0, 1.5);
  const test::Manufactured ms{2.0, 2.0, 1.5, 0.0};
  const StaggeredVector f = ms.force(g, 0.0, 0.0, 1.0);
  StokesSolver s(g, {0.0, 1.0}, 1, Planning::estimate);
  FlowField ref(g), out(g);
  s.solve(f, ref);
  VariableViscositySolver vs(g, 0.0, 1.0, 1.0, {1e-12, 50, 10}, 1, Planning::estimate);
  const auto rep = vs.solve(ViscosityField(g), f, out);
  EXPECT_LE(rep.iterations, 1);
  EXPECT_LT(test::velocity_error(out.u, ref.u), 1e-12);
  EXPECT_LT(test::pressure_error(out.p, ref.p), 1e-11);
}

TEST(VariableViscositySolver, ManufacturedSolutionWithSmoothViscosityConvergesAtSecondOrder) {
  const test::Manufactured ms{3.0, 2.0, 2.0, 0.0};
  const SmoothViscosity sv{ms.lx, ms.ly, ms.lz, 2.0};
  double prev = 0;
  for (int r : {1, 2, 4}) {
    const Grid g(12 * r, 16 * r, 10 * r, ms.lx, ms.ly, ms.lz);
    const auto mu = ViscosityField::from_function(g, [&](double x, double y, double z) { return sv.mu(x, y, z); });
    VariableViscositySolver vs(g, 0.0, 1.0, preconditioner_viscosity(mu.min(), mu.max()), {1e-10, 200, 30}, 2,
                               Planning::estimate);
    FlowField out(g);
    const auto rep = vs.solve(mu, variable_force(ms, sv, g), out);
    const double err = test::velocity_error(out.u, ms.exact(g, 0.0).u), div = max_abs_divergence(g, out.u);
    if (prev > 0) {
      const double order = std::log2(prev / err);
      std::printf("smooth mu MMS %dx%dx%d: |e_u| %.3e (order %.2f), %d iterations, max|div| %.1e\n", g.nx, g.ny, g.nz,
                  err, order, rep.iterations, div);
      EXPECT_GE(order, 1.8);
    } else {
      std::printf("smooth mu MMS %dx%dx%d: |e_u| %.3e, %d iterations, max|div| %.1e\n", g.nx, g.ny, g.nz, err,
                  rep.iterations, div);
    }
    EXPECT_LT(div, 1e-11);
    prev = err;
  }
}

TEST(VariableViscositySolver, ConvergesForViscosityRatiosFromATenthToTen) {
  const test::Manufactured ms{3.0, 2.0, 2.0, 0.0};
  for (double lambda : {0.1, 2.0, 10.0}) {
    double prev = 0;
    for (int r : {1, 2}) {
      const Grid g(12 * r, 16 * r, 10 * r, ms.lx, ms.ly, ms.lz);
      const SmoothViscosity sv{ms.lx, ms.ly, ms.lz, lambda};
      const auto mu = ViscosityField::from_function(g, [&](double x, double y, double z) { return sv.mu(x, y, z); });
      VariableViscositySolver vs(g, 0.0, 1.0, preconditioner_viscosity(mu.min(), mu.max()), {1e-10, 200, 30}, 2,
                                 Planning::estimate);
      FlowField out(g);
      const auto rep = vs.solve(mu, variable_force(ms, sv, g), out);
      const double err = test::velocity_error(out.u, ms.exact(g, 0.0).u);
      std::printf("smooth mu lambda=%g on %dx%dx%d: %d GMRES iterations, residual %.1e, |e_u| %.3e (order %.2f)\n", lambda,
                  g.nx, g.ny, g.nz, rep.iterations, rep.residual, err, prev > 0 ? std::log2(prev / err) : 0.0);
      EXPECT_LE(rep.residual, 1e-10);
      EXPECT_LT(max_abs_divergence(g, out.u), 1e-11);
      if (r == 2) {
        // Second order at every contrast (measured 1.99, 1.98, 2.00 for lambda = 0.1, 2, 10), and the
        // error of the mu = 1-like discretisation (2.4e-2 to 2.8e-2 measured; Stokes with mu = 1:
        // 2.2e-2): an operator that mishandles the contrast converges slower or to a larger error.
        EXPECT_GE(std::log2(prev / err), 1.8) << "lambda = " << lambda;
        EXPECT_LT(err, 0.035) << "lambda = " << lambda;
      }
      prev = err;
    }
  }
}

TEST(VariableViscositySolver, ThrowsWhenGmresDoesNotConverge) {
  const test::Manufactured ms{3.0, 2.0, 2.0, 0.0};
  const Grid g(12, 16, 10, ms.lx, ms.ly, ms.lz);
  const SmoothViscosity sv{ms.lx, ms.ly, ms.lz, 10.0};
  const auto mu = ViscosityField::from_function(g, [&](double x, double y, double z) { return sv.mu(x, y, z); });
  VariableViscositySolver vs(g, 0.0, 1.0, 1.0, {1e-14, 3, 30}, 1, Planning::estimate);
  FlowField out(g);
  EXPECT_THROW(vs.solve(mu, variable_force(ms, sv, g), out), NumericalError);
}

// options.guess_from_flow: GMRES starts from the perturbation of the flow `out` holds. From the
// solution of a nearby problem (the force 1 % different) it needs fewer iterations and reaches the
// same solution to the tolerance; from the exact solution none; and when the solution is 0 (walls
// at rest, no force) a guess of garbage gives 0. Catches: the guess ignored, the walls' U not
// taken off (the first iterate off by U), the tolerance taken relative to the guess's residual
// (more iterations, or a looser solution), a nonzero guess returned for a zero solution.
TEST(VariableViscositySolver, AGuessFromTheLastSolutionConvergesSoonerToTheSameSolution) {
  const test::Manufactured ms{3.0, 2.0, 2.0, 0.0};
  const Grid g(12, 16, 10, ms.lx, ms.ly, ms.lz);
  const SmoothViscosity sv{ms.lx, ms.ly, ms.lz, 5.0};
  const auto mu = ViscosityField::from_function(g, [&](double x, double y, double z) { return sv.mu(x, y, z); });
  const double mu0 = preconditioner_viscosity(mu.min(), mu.max());
  const StaggeredVector f = variable_force(ms, sv, g);
  StaggeredVector f2 = f;
  for (auto* a : {&f2.x, &f2.y, &f2.z})
    for (double& v : *a) v *= 1.01;
  VariableViscositySolver cold(g, 0.0, 1.0, mu0, {1e-10, 200, 30}, 1, Planning::estimate);
  VariableViscositySolver warm(g, 0.0, 1.0, mu0, {1e-10, 200, 30, true}, 1, Planning::estimate);
  FlowField a(g), b(g);
  cold.solve(mu, f, a);
  b = a;  // the last step's solution
  const KrylovReport from_zero = cold.solve(mu, f2, a);
  const KrylovReport from_last = warm.solve(mu, f2, b);
  EXPECT_LT(from_last.iterations, from_zero.iterations);
  EXPECT_LE(from_last.residual, 1e-10);
  EXPECT_LT(test::velocity_error(b.u, a.u), 1e-8);
  // Started from the solution itself: converged before the first iteration.
  EXPECT_EQ(warm.solve(mu, f2, b).iterations, 0);
  // No force and walls at rest: the solution is 0 whatever the flow held.
  VariableViscositySolver at_rest(g, 0.0, 1.0, mu0, {1e-10, 200, 30, true}, 1, Planning::estimate, BaseFlow::poiseuille(g.ly));
  FlowField garbage(g);
  for (double& v : garbage.u.x) v = 3.0;
  StaggeredVector none(g);
  const BaseFlow still = BaseFlow::poiseuille(g.ly);
  at_rest.solve(mu, none, garbage);
  double largest = 0;
  for (double v : garbage.u.x) largest = std::max(largest, std::abs(v - still.walls(0.0)));
  EXPECT_EQ(largest, 0.0);
}
