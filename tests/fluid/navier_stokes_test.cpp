// Catches: a time scheme that is not second order (manufactured solution with advection, forcing in
// all components, refined in h and dt together and in dt alone; velocity and pressure), wrong base-shear advection terms or
// wall handling (pure shear must stay exact; the impulsively started walls must follow the series
// solution; a single decaying Fourier mode its exact decay), a steady state that is not the
// Poiseuille profile, a variable-viscosity step that disagrees with the constant one for mu = 1
// or does not relax to the layered shear solution, divergence above round-off, results that depend
// on the thread count, and restart state that is incomplete (a resumed
// run must be bitwise identical to an uninterrupted one).
#include "capsflow/fluid/navier_stokes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "capsflow/core/error.hpp"
#include "capsflow/fluid/operators.hpp"
#include "manufactured.hpp"

using namespace capsflow;
using namespace capsflow::fluid;
using test::max_abs;

TEST(NavierStokes, PureShearStaysExact) {
  const Grid g(12, 10, 8, 3.0, 2.0, 2.0);
  NavierStokes ns(g, 5.0, 0.05, 2, Planning::estimate);
  const StaggeredVector f(g);
  for (int n = 0; n < 20; ++n) ns.step(f);
  double err = 0;
  for (int j = 0; j < g.ny; ++j)
    for (std::size_t q = 0; q < g.plane(); ++q)
      err = std::max(err, std::abs(ns.flow().u.x[g.index(j, 0, 0) + q] - g.y(Location::x_face, j)));
  EXPECT_LT(err, 1e-13);
  EXPECT_LT(max_abs(ns.flow().u.y), 1e-13);
  EXPECT_LT(max_abs(ns.flow().u.z), 1e-13);
  EXPECT_LT(max_abs_divergence(g, ns.flow().u), 1e-12);
  EXPECT_DOUBLE_EQ(ns.time(), 20 * 0.05);
}

// Walls at +-L/2 set moving at t = 0 from rest: u = y + sum_n b_n sin(2 n pi y/L) exp(-(2 n pi/L)^2 t/Re),
// b_n = (-1)^n L/(n pi).
TEST(NavierStokes, ImpulsivelyStartedWallsFollowTheSeriesSolution) {
  const double re = 2.0, L = 2.0, tend = 0.2;
  double prev = 0;
  for (int ny : {16, 32, 64}) {
    const Grid g(4, ny, 4, 1.0, L, 1.0);
    const double dt = tend / (ny * 2);
    NavierStokes ns(g, re, dt, 1, Planning::estimate);
    ns.set_rest();
    const StaggeredVector f(g);
    const int nsteps = static_cast<int>(std::lround(tend / dt));
    for (int n = 0; n < nsteps; ++n) ns.step(f);
    double err = 0;
    for (int j = 0; j < ny; ++j) {
      const double y = g.y(Location::x_face, j);
      double u = y;
      for (int m = 1; m <= 4000; ++m) {
        const double k = 2 * m * std::numbers::pi / L;
        u += (m % 2 ? -1.0 : 1.0) * L / (m * std::numbers::pi) * std::sin(k * y) * std::exp(-k * k * tend / re);
      }
      err = std::max(err, std::abs(ns.flow().u.x[g.index(j, 1, 2)] - u));
    }
    if (prev > 0) {
      const double order = std::log2(prev / err);
      std::printf("Stokes first problem Ny=%d: max error %.3e (order %.2f)\n", ny, err, order);
      EXPECT_GE(order, 1.8);
    } else {
      std::printf("Stokes first problem Ny=%d: max error %.3e\n", ny, err);
    }
    EXPECT_LT(max_abs_divergence(g, ns.flow().u), 1e-12);
    prev = err;
  }
}

// u' = A cos(pi y/Ly) cos(c z) exp(-(pi^2/Ly^2 + c^2) t/Re), v = w = 0 solves the full Navier-Stokes
// equations (its advection by itself and by the shear vanishes identically).
TEST(NavierStokes, SingleFourierModeDecaysAtTheExactRate) {
  const double re = 10.0, lx = 2.0, ly = 2.0, lz = 3.0, tend = 1.0, A = 0.3;
  const double c = 2 * std::numbers::pi / lz, rate = (std::numbers::pi * std::numbers::pi / (ly * ly) + c * c) / re;
  double prev = 0;
  for (int r : {1, 2, 4}) {
    const Grid g(4, 8 * r, 6 * r, lx, ly, lz);
    const double dt = 0.1 / r;
    NavierStokes ns(g, re, dt, 1, Planning::estimate);
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
        for (int k = 0; k < g.nz; ++k)
          ns.flow().u.x[g.index(j, i, k)] += A * std::cos(std::numbers::pi * g.y(Location::x_face, j) / ly) *
                                             std::cos(c * g.z(Location::x_face, k));
    const StaggeredVector f(g);
    const int nsteps = static_cast<int>(std::lround(tend / dt));
    for (int n = 0; n < nsteps; ++n) ns.step(f);
    double err = 0;
    for (int j = 0; j < g.ny; ++j)
      for (int k = 0; k < g.nz; ++k) {
        const double y = g.y(Location::x_face, j);
        const double ex = y + A * std::cos(std::numbers::pi * y / ly) * std::cos(c * g.z(Location::x_face, k)) *
                                  std::exp(-rate * tend);
        err = std::max(err, std::abs(ns.flow().u.x[g.index(j, 2, k)] - ex));
      }
    if (prev > 0) {
      const double order = std::log2(prev / err);
      std::printf("single mode decay %dx%dx%d dt=%.3f: max error %.3e (order %.2f)\n", g.nx, g.ny, g.nz, dt, err, order);
      EXPECT_GE(order, 1.8);
    } else {
      std::printf("single mode decay %dx%dx%d dt=%.3f: max error %.3e\n", g.nx, g.ny, g.nz, dt, err);
    }
    EXPECT_LT(max_abs(ns.flow().u.y), 1e-13);
    EXPECT_LT(max_abs_divergence(g, ns.flow().u), 1e-12);
    prev = err;
  }
}

// Catches: a backward-Euler option that does not damp grid-scale modes (or damps them as weakly
// as Crank-Nicolson), a wrong explicit weight 1 - beta, and an automatic choice with the
// threshold dt = Re h^2 on the wrong side. The z-Nyquist mode (-1)^k times a wall mode in y is
// stepped once at dt = 100 Re h^2: Crank-Nicolson multiplies it by (1 - r)/(1 + r) ~ -0.99,
// backward Euler by 1/(1 + 2r) ~ 0.0025 (r = dt lambda / (2 Re), lambda ~ 4/h^2 + (pi/Ly)^2).
TEST(NavierStokes, BackwardEulerDampsTheGridScaleModesThatCrankNicolsonLetsRing) {
  const Grid g(4, 16, 16, 2.0, 2.0, 2.0);
  const double re = 0.01, h = g.hz, dt = 100 * re * h * h, A = 1e-3;
  auto amplitude = [&](const NavierStokes& ns) {
    double a = 0;
    for (int k = 0; k < g.nz; ++k) {
      const int j = g.ny / 2;
      a += (ns.flow().u.x[g.index(j, 1, k)] - g.y(Location::x_face, j)) * (k % 2 ? -1.0 : 1.0);
    }
    return a;
  };
  double ratio[2];
  for (int s = 0; s < 2; ++s) {
    NavierStokes ns(g, re, dt, 1, Planning::estimate, s == 0 ? 0.5 : 1.0);
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
        for (int k = 0; k < g.nz; ++k)
          ns.flow().u.x[g.index(j, i, k)] += A * std::cos(std::numbers::pi * g.y(Location::x_face, j) / g.ly) * (k % 2 ? -1.0 : 1.0);
    const double before = amplitude(ns);
    ns.step(StaggeredVector(g));
    ratio[s] = amplitude(ns) / before;
    EXPECT_LT(max_abs_divergence(g, ns.flow().u), 1e-12);
  }
  std::printf("grid-scale mode after one step at dt = 100 Re h^2: Crank-Nicolson x %.4f, backward Euler x %.5f\n", ratio[0],
              ratio[1]);
  EXPECT_LT(ratio[0], -0.95);
  EXPECT_GT(ratio[1], 0.0);
  EXPECT_LT(ratio[1], 0.01);
  EXPECT_EQ(viscous_implicitness(ViscousScheme::automatic, re, dt, h), 1.0);
  EXPECT_EQ(viscous_implicitness(ViscousScheme::automatic, re, 0.5 * re * h * h, h), 0.5);
  EXPECT_EQ(viscous_implicitness(ViscousScheme::crank_nicolson, re, dt, h), 0.5);
  EXPECT_EQ(viscous_implicitness(ViscousScheme::backward_euler, re, 1e-9, h), 1.0);
}

namespace {

// Runs the manufactured flow from its exact state at t = 0 to tend; returns the final solver state.
FlowField run_manufactured(const test::Manufactured& ms, const Grid& g, double re, double dt, double tend,
                           double* max_div) {
  NavierStokes ns(g, re, dt, 1, Planning::estimate);
  ns.flow() = ms.exact(g, 0.0);
  const int nsteps = static_cast<int>(std::lround(tend / dt));
  const test::Manufactured::Forcing forcing(ms, g, 0.0, 1.0, re);
  StaggeredVector f(g);
  *max_div = 0;
  for (int n = 0; n < nsteps; ++n) {
    forcing.at(ns.time() + dt / 2, f);
    ns.step(f);
    *max_div = std::max(*max_div, max_abs_divergence(g, ns.flow().u));
  }
  return ns.flow();
}

}  // namespace

TEST(NavierStokes, ManufacturedSolutionConvergesAtSecondOrderInSpaceAndTime) {
  const test::Manufactured ms{3.0, 2.0, 2.0, 2.0};
  const double re = 4.0, tend = 0.4;
  double eu_prev = 0, ep_prev = 0;
  for (int r : {1, 2, 4}) {
    const Grid g(12 * r, 16 * r, 10 * r, ms.lx, ms.ly, ms.lz);
    const double dt = 0.04 / r;
    double div = 0;
    const FlowField out = run_manufactured(ms, g, re, dt, tend, &div);
    const FlowField ex = ms.exact(g, tend);
    const double eu = test::velocity_error(out.u, ex.u);
    const double ep = test::pressure_error(out.p, ms.exact(g, tend - dt / 2).p);  // p is at t^{n+1/2}
    if (r == 1) {
      std::printf("NS MMS %dx%dx%d dt=%.3f: |e_u| %.3e |e_p| %.3e max|div| %.1e\n", g.nx, g.ny, g.nz, dt, eu, ep, div);
    } else {
      const double ou = std::log2(eu_prev / eu), op = std::log2(ep_prev / ep);
      std::printf("NS MMS %dx%dx%d dt=%.3f: |e_u| %.3e (order %.2f) |e_p| %.3e (order %.2f) max|div| %.1e\n", g.nx,
                  g.ny, g.nz, dt, eu, ou, ep, op, div);
      EXPECT_GE(ou, 1.8);
      // The pressure at t^{n+1/2}: orders 1.92 and 1.96 measured (docs/fluid.md), 1.85 required.
      // Mutation tried by hand: the mean-mode pressure integrated with the face force below instead
      // of its own (StokesSolver::solve_mean_mode, half a cell off) gives 1.82 and 1.78 and fails
      // here only (the velocity is unaffected). Comparing with the exact p at t^{n+1} instead of
      // t^{n+1/2} is not seen (1.91, 1.89: the spatial error dominates at these steps).
      EXPECT_GE(op, 1.85);
    }
    EXPECT_LT(div, 1e-11);
    eu_prev = eu;
    ep_prev = ep;
  }
}

// Fixed grid, dt halved twice: the differences between successive solutions shrink 4x per halving.
TEST(NavierStokes, TimeErrorIsSecondOrder) {
  const test::Manufactured ms{3.0, 2.0, 2.0, 2.0};
  const Grid g(12, 16, 10, ms.lx, ms.ly, ms.lz);
  const double re = 4.0, tend = 0.4;
  double div = 0;
  const FlowField a = run_manufactured(ms, g, re, 0.08, tend, &div);
  const FlowField b = run_manufactured(ms, g, re, 0.04, tend, &div);
  const FlowField c = run_manufactured(ms, g, re, 0.02, tend, &div);
  const FlowField d = run_manufactured(ms, g, re, 0.01, tend, &div);
  const double d1 = test::velocity_error(a.u, b.u), d2 = test::velocity_error(b.u, c.u),
               d3 = test::velocity_error(c.u, d.u);
  const double o1 = std::log2(d1 / d2), o2 = std::log2(d2 / d3);
  std::printf("NS time self-convergence, dt = 0.08/0.04/0.02/0.01: differences %.3e %.3e %.3e, orders %.2f %.2f\n",
              d1, d2, d3, o1, o2);
  EXPECT_GE(o1, 1.8);
  EXPECT_GE(o2, 1.8);
  EXPECT_LT(div, 1e-11);
}

TEST(NavierStokes, UniformBodyForceReachesDiscretePoiseuille) {
  const Grid g(4, 16, 4, 1.0, 2.0, 1.0);
  NavierStokes ns(g, 1.0, 0.05, 1, Planning::estimate);
  StaggeredVector f(g);
  std::fill(f.x.begin(), f.x.end(), 2.0);
  for (int n = 0; n < 600; ++n) ns.step(f);  // t = 30, decay time Re Ly^2/pi^2 = 0.4
  double err = 0;
  for (int j = 0; j < g.ny; ++j) {
    const double y = g.y(Location::x_face, j);
    err = std::max(err, std::abs(ns.flow().u.x[g.index(j, 0, 0)] - (y + (1 - y * y) + 2.0 * g.hy * g.hy / 8)));
  }
  EXPECT_LT(err, 1e-12);
}

TEST(NavierStokes, ResumedRunIsBitwiseIdenticalToAnUninterruptedOne) {
  const test::Manufactured ms{3.0, 2.0, 2.0, 2.0};
  const Grid g(12, 10, 8, ms.lx, ms.ly, ms.lz);
  const double re = 4.0, dt = 0.05;
  NavierStokes a(g, re, dt, 2, Planning::estimate);
  a.flow() = ms.exact(g, 0.0);
  for (int n = 0; n < 6; ++n) a.step(ms.force(g, a.time() + dt / 2, 0.0, 1.0, re));
  NavierStokes b(g, re, dt, 2, Planning::estimate);
  b.flow() = ms.exact(g, 0.0);
  for (int n = 0; n < 3; ++n) b.step(ms.force(g, b.time() + dt / 2, 0.0, 1.0, re));
  NavierStokes c(g, re, dt, 2, Planning::estimate);  // restart from b's plain arrays
  c.flow().u = b.flow().u;
  c.previous_advection() = b.previous_advection();
  c.set_previous_advection_valid(b.has_previous_advection());
  c.set_time(b.time());
  c.set_steps(b.steps());
  for (int n = 0; n < 3; ++n) c.step(ms.force(g, c.time() + dt / 2, 0.0, 1.0, re));
  EXPECT_EQ(a.flow().u.x, c.flow().u.x);
  EXPECT_EQ(a.flow().u.y, c.flow().u.y);
  EXPECT_EQ(a.flow().u.z, c.flow().u.z);
  EXPECT_EQ(a.flow().p, c.flow().p);
  EXPECT_EQ(c.steps(), 6);
}

// A solver whose step is changed (set_time_step, for the sub-steps after an instability) is the
// solver of the new step: the same steps from the same state, bitwise, also with the implicitness
// changed and with the variable-viscosity solver rebuilt.
TEST(NavierStokes, ChangingTheTimeStepGivesTheSolverOfTheNewStep) {
  const test::Manufactured ms{3.0, 2.0, 2.0, 2.0};
  const Grid g(12, 10, 8, ms.lx, ms.ly, ms.lz);
  const double re = 4.0, dt = 0.05;
  for (const double beta : {0.5, 1.0}) {
    NavierStokes changed(g, re, 4 * dt, 1, Planning::estimate, 1.5 - beta), made(g, re, dt, 1, Planning::estimate, beta);
    changed.set_time_step(dt, beta);
    EXPECT_EQ(changed.dt(), dt);
    EXPECT_EQ(changed.implicitness(), beta);
    changed.flow() = ms.exact(g, 0.0);
    made.flow() = ms.exact(g, 0.0);
    for (int n = 0; n < 3; ++n) {
      const StaggeredVector f = ms.force(g, made.time() + dt / 2, 0.0, 1.0, re);
      changed.step(f);
      made.step(f);
    }
    EXPECT_EQ(changed.flow().u.x, made.flow().u.x) << beta;
    EXPECT_EQ(changed.flow().u.y, made.flow().u.y) << beta;
    EXPECT_EQ(changed.flow().p, made.flow().p) << beta;
  }
  NavierStokes changed(g, re, 4 * dt, 1, Planning::estimate), made(g, re, dt, 1, Planning::estimate);
  changed.enable_variable_viscosity(1.0, {1e-12, 50, 10});
  made.enable_variable_viscosity(1.0, {1e-12, 50, 10});
  changed.set_time_step(dt, 0.5);
  changed.flow() = ms.exact(g, 0.0);
  made.flow() = ms.exact(g, 0.0);
  const ViscosityField one(g);
  const StaggeredVector f = ms.force(g, dt / 2, 0.0, 1.0, re);
  changed.step(f, one);
  made.step(f, one);
  EXPECT_EQ(changed.flow().u.x, made.flow().u.x);
  EXPECT_EQ(changed.flow().p, made.flow().p);
}

// The variable-viscosity step with mu = 1 everywhere must agree with the constant-viscosity step.
TEST(NavierStokes, VariableViscosityStepWithUnitViscosityMatchesTheConstantStep) {
  const test::Manufactured ms{3.0, 2.0, 2.0, 2.0};
  const Grid g(12, 10, 8, ms.lx, ms.ly, ms.lz);
  const double re = 4.0, dt = 0.05;
  NavierStokes a(g, re, dt, 1, Planning::estimate), b(g, re, dt, 1, Planning::estimate);
  b.enable_variable_viscosity(1.0, {1e-12, 50, 10});
  a.flow() = ms.exact(g, 0.0);
  b.flow() = ms.exact(g, 0.0);
  const ViscosityField one(g);
  for (int n = 0; n < 4; ++n) {
    const StaggeredVector f = ms.force(g, a.time() + dt / 2, 0.0, 1.0, re);
    a.step(f);
    const KrylovReport rep = b.step(f, one);
    EXPECT_LE(rep.iterations, 1);
  }
  EXPECT_LT(test::velocity_error(a.flow().u, b.flow().u), 1e-11);
  EXPECT_LT(test::pressure_error(a.flow().p, b.flow().p), 1e-10);
}

// Layered viscosity (1 below y_c, lambda above): the flow started as uniform shear relaxes to the
// exact piecewise-linear profile of constant shear stress.
TEST(NavierStokes, LayeredViscosityRelaxesToThePiecewiseLinearShear) {
  const Grid g(4, 16, 4, 1.0, 2.0, 1.0);
  const int jc = 10;
  const double yc = g.y(Location::centre, jc), lambda = 0.5;
  const auto mu = ViscosityField::from_function(g, [&](double, double y, double) { return y > yc ? lambda : 1.0; });
  NavierStokes ns(g, 1.0, 0.1, 1, Planning::estimate);
  ns.enable_variable_viscosity(preconditioner_viscosity(mu.min(), mu.max()), {1e-12, 100, 20});
  const StaggeredVector f(g);
  for (int n = 0; n < 400; ++n) ns.step(f, mu);  // t = 40, slowest decay time ~ Re Ly^2/(pi^2 lambda) = 0.8
  const double tau = 2.0 / ((yc + 1) + (1 - yc) / lambda);
  double err = 0;
  for (int j = 0; j < g.ny; ++j) {
    const double y = g.y(Location::x_face, j);
    const double ex = y <= yc ? -1 + tau * (y + 1) : 1 - tau / lambda * (1 - y);
    err = std::max(err, std::abs(ns.flow().u.x[g.index(j, 1, 1)] - ex));
  }
  EXPECT_LT(err, 1e-10);
  EXPECT_LT(max_abs_divergence(g, ns.flow().u), 1e-12);
}

// Manufactured flow with advection and a smooth mu(x, y, z) (lambda = 3), refined in h and dt together.
TEST(NavierStokes, VariableViscosityManufacturedSolutionConvergesAtSecondOrder) {
  const test::Manufactured ms{3.0, 2.0, 2.0, 2.0};
  const test::SmoothViscosity sv{ms.lx, ms.ly, ms.lz, 3.0};
  const double re = 4.0, tend = 0.4;
  double prev = 0;
  for (int r : {1, 2}) {
    const Grid g(12 * r, 16 * r, 10 * r, ms.lx, ms.ly, ms.lz);
    const double dt = 0.04 / r;
    const auto mu = ViscosityField::from_function(g, [&](double x, double y, double z) { return sv.mu(x, y, z); });
    NavierStokes ns(g, re, dt, 1, Planning::estimate);
    ns.enable_variable_viscosity(preconditioner_viscosity(mu.min(), mu.max()), {1e-11, 200, 20});
    ns.flow() = ms.exact(g, 0.0);
    const test::VariableForcing forcing(ms, sv, g, re);
    StaggeredVector f(g);
    int its = 0;
    double div = 0;
    const int nsteps = static_cast<int>(std::lround(tend / dt));
    for (int n = 0; n < nsteps; ++n) {
      forcing.at(ns.time() + dt / 2, f);
      its = std::max(its, ns.step(f, mu).iterations);
      div = std::max(div, max_abs_divergence(g, ns.flow().u));
    }
    const double err = test::velocity_error(ns.flow().u, ms.exact(g, tend).u);
    if (prev > 0) {
      std::printf("NS variable-mu MMS %dx%dx%d dt=%.3f: |e_u| %.3e (order %.2f), <= %d GMRES iterations/step\n", g.nx,
                  g.ny, g.nz, dt, err, std::log2(prev / err), its);
      EXPECT_GE(std::log2(prev / err), 1.8);
    } else {
      std::printf("NS variable-mu MMS %dx%dx%d dt=%.3f: |e_u| %.3e, <= %d GMRES iterations/step\n", g.nx, g.ny, g.nz,
                  dt, err, its);
    }
    EXPECT_LT(div, 1e-11);
    prev = err;
  }
}

TEST(NavierStokes, VariableViscosityStepNeedsToBeEnabled) {
  const Grid g(4, 4, 4, 1.0, 1.0, 1.0);
  NavierStokes ns(g, 1.0, 0.1, 1, Planning::estimate);
  EXPECT_THROW(ns.step(StaggeredVector(g), ViscosityField(g)), UnsupportedError);
}

// Our loops split work so that results do not depend on the thread count; with FFTW_ESTIMATE plans
// the FFTs (FFTW 3.3.10) do not either, so 1 and 2 threads give bitwise the same flow. (With
// FFTW_MEASURE the plan itself may differ between runs; then only same-plan runs are identical.)
TEST(NavierStokes, OneAndTwoThreadsGiveBitwiseIdenticalFlows) {
  const Grid g(48, 40, 36, 4.0, 2.0, 4.0);  // large enough for the threaded loops to engage
  StaggeredVector f(g);
  for (auto* a : {&f.x, &f.y, &f.z})
    for (std::size_t q = 0; q < a->size(); ++q) (*a)[q] = std::sin(0.01 * static_cast<double>(q));
  NavierStokes a(g, 2.0, 0.05, 1, Planning::estimate), b(g, 2.0, 0.05, 2, Planning::estimate);
  for (int n = 0; n < 3; ++n) {
    a.step(f);
    b.step(f);
  }
  EXPECT_EQ(a.flow().u.x, b.flow().u.x);
  EXPECT_EQ(a.flow().u.y, b.flow().u.y);
  EXPECT_EQ(a.flow().u.z, b.flow().u.z);
  EXPECT_EQ(a.flow().p, b.flow().p);
}

TEST(NavierStokes, RejectsNonPositiveReynoldsOrTimeStep) {
  const Grid g(4, 4, 4, 1.0, 1.0, 1.0);
  EXPECT_THROW(NavierStokes(g, 0.0, 0.1, 1, Planning::estimate), ConfigError);
  EXPECT_THROW(NavierStokes(g, 1.0, 0.0, 1, Planning::estimate), ConfigError);
}
