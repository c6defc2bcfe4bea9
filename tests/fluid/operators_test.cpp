// Catches: errors in the physical-space MAC stencils that define the discrete equations: advection
// that is not zero for the base shear or not second-order accurate (including next to the walls),
// a divergence/gradient pair whose composition is not -k2 (the modified wavenumber the spectral
// solver uses), and a divergence that is not second order on a divergence-free field.
#include "capsflow/fluid/operators.hpp"
#include "capsflow/fluid/base_flow.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "manufactured.hpp"

using namespace capsflow::fluid;
using test::max_abs;

TEST(Operators, AdvectionOfTheBaseShearIsZero) {
  const Grid g(6, 8, 5, 2.0, 2.0, 1.0);
  FlowField f(g);
  set_laminar(g, BaseFlow::shear(), f);
  StaggeredVector adv(g);
  advection(g, f.u, adv);
  EXPECT_EQ(max_abs(adv.x), 0.0);
  EXPECT_EQ(max_abs(adv.y), 0.0);
  EXPECT_EQ(max_abs(adv.z), 0.0);
}

TEST(Operators, AdvectionIsSecondOrderAccurate) {
  const test::Manufactured ms{3.0, 2.0, 2.0, 0.0};
  double prev = 0;
  for (int r : {1, 2, 4}) {
    const Grid g(12 * r, 16 * r, 10 * r, ms.lx, ms.ly, ms.lz);
    const FlowField ex = ms.exact(g, 0.0);
    StaggeredVector adv(g);
    advection(g, ex.u, adv);
    const StaggeredVector exact_adv = [&] {  // rho (u.grad)u of the total flow, rho = 1, from the MMS force
      const StaggeredVector with = ms.force(g, 0.0, 0.0, 1.0, 1.0), without = ms.force(g, 0.0, 0.0, 1.0, 0.0);
      StaggeredVector d(g);
      for (std::size_t q = 0; q < d.x.size(); ++q) d.x[q] = with.x[q] - without.x[q];
      for (std::size_t q = 0; q < d.y.size(); ++q) d.y[q] = with.y[q] - without.y[q];
      for (std::size_t q = 0; q < d.z.size(); ++q) d.z[q] = with.z[q] - without.z[q];
      return d;
    }();
    double err = 0;  // interior y-faces only for v (walls carry no equation)
    err = std::max(test::max_abs_diff(adv.x, exact_adv.x), test::max_abs_diff(adv.z, exact_adv.z));
    for (int j = 1; j < g.ny; ++j)
      for (std::size_t q = g.index(j, 0, 0); q < g.index(j + 1, 0, 0); ++q) err = std::max(err, std::abs(adv.y[q] - exact_adv.y[q]));
    if (prev > 0) {
      std::printf("advection %dx%dx%d: max error %.3e (order %.2f)\n", g.nx, g.ny, g.nz, err, std::log2(prev / err));
      EXPECT_GE(std::log2(prev / err), 1.8);
    }
    prev = err;
  }
}

TEST(Operators, DivergenceOfGradientIsMinusModifiedWavenumberSquared) {
  const Grid g(8, 6, 10, 2.0, 1.0, 3.0);
  RealArray p(g.size(Location::centre)), div(g.size(Location::centre));
  const double tx = 2 * std::numbers::pi * 3 / g.nx, tz = 2 * std::numbers::pi * 2 / g.nz;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      for (int k = 0; k < g.nz; ++k) p[g.index(j, i, k)] = std::cos(tx * i + tz * k + 0.4);  // y-independent
  StaggeredVector grad(g);
  gradient(g, p, grad);
  divergence(g, grad, div);
  const double k2 = std::pow(2 / g.hx * std::sin(tx / 2), 2) + std::pow(2 / g.hz * std::sin(tz / 2), 2);
  double err = 0;
  for (int j = 1; j < g.ny - 1; ++j)  // away from the walls, where grad_y p = 0 on the wall faces
    for (int q = 0; q < static_cast<int>(g.plane()); ++q)
      err = std::max(err, std::abs(div[g.index(j, 0, 0) + q] + k2 * p[g.index(j, 0, 0) + q]));
  EXPECT_LT(err, 1e-12 * k2);
}

TEST(Operators, DivergenceOfASampledDivergenceFreeFieldIsSecondOrder) {
  const test::Manufactured ms{3.0, 2.0, 2.0, 0.0};
  const double e1 = max_abs_divergence(Grid(12, 16, 10, 3, 2, 2), ms.exact(Grid(12, 16, 10, 3, 2, 2), 0).u);
  const double e2 = max_abs_divergence(Grid(24, 32, 20, 3, 2, 2), ms.exact(Grid(24, 32, 20, 3, 2, 2), 0).u);
  std::printf("divergence of sampled field: %.3e -> %.3e (order %.2f)\n", e1, e2, std::log2(e1 / e2));
  EXPECT_GE(std::log2(e1 / e2), 1.8);
}

// sharpen(): u - beta sum_k delta_k^2 u with the undivided second differences. Catches a divided
// difference (a factor 1/h^2), an axis left out, a wrong sign, the linear wall profile not kept
// (the shear's ghost values), and the y wall levels overwritten.
TEST(Operators, SharpenSubtractsBetaTimesTheUndividedSecondDifferences) {
  const Grid g(8, 10, 6, 2.0, 2.5, 1.5);
  const double beta = 0.3, kx = 2 * std::numbers::pi / g.lx, kz = 2 * std::numbers::pi / g.lz;
  StaggeredVector u(g), out(g);
  // x: the shear u = y plus a quadratic in y; y: a wave in x; z: a wave in z.
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      for (int k = 0; k < g.nz; ++k) {
        const double y = g.y(Location::x_face, j);
        u.x[g.index(j, i, k)] = y + 0.7 * y * y;
        u.z[g.index(j, i, k)] = std::sin(kz * g.z(Location::z_face, k));
      }
  for (int j = 0; j <= g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      for (int k = 0; k < g.nz; ++k) u.y[g.index(j, i, k)] = std::cos(kx * g.x(Location::y_face, i)) + j;
  const double wall = 0.5 * g.ly + 0.7 * 0.25 * g.ly * g.ly;  // u.x at y = +-Ly/2 (the quadratic is even)
  sharpen(g, u, -0.5 * g.ly + 0.7 * 0.25 * g.ly * g.ly, wall, beta, out);
  for (int j = 1; j + 1 < g.ny; ++j)  // interior levels: the quadratic's second difference is 2 * 0.7 h^2
    for (int i = 0; i < g.nx; ++i)
      for (int k = 0; k < g.nz; ++k) {
        const std::size_t c = g.index(j, i, k);
        EXPECT_NEAR(out.x[c], u.x[c] - beta * 2 * 0.7 * g.hy * g.hy, 1e-13);
        EXPECT_NEAR(out.z[c], u.z[c] * (1 - beta * 2 * (std::cos(kz * g.hz) - 1)), 1e-13);
      }
  for (int j = 0; j <= g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      for (int k = 0; k < g.nz; ++k) {
        const std::size_t c = g.index(j, i, k);
        const double wave = std::cos(kx * g.x(Location::y_face, i));
        // The j term is linear in y: no second difference; the wall levels are copied.
        const double expected = j == 0 || j == g.ny ? u.y[c] : u.y[c] - beta * wave * 2 * (std::cos(kx * g.hx) - 1);
        EXPECT_NEAR(out.y[c], expected, 1e-13);
      }
  // The shear alone is kept exactly, next to the walls too (its ghost values are linear).
  StaggeredVector shear(g);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      for (int k = 0; k < g.nz; ++k) shear.x[g.index(j, i, k)] = g.y(Location::x_face, j);
  sharpen(g, shear, -0.5 * g.ly, 0.5 * g.ly, beta, out);
  for (std::size_t c = 0; c < shear.x.size(); ++c) EXPECT_NEAR(out.x[c], shear.x[c], 1e-14);
}

// sharpen() against a plain reference on random fields over an anisotropic grid, every level and
// component included (the ghost 2 u_wall - u at the walls for u and w, w's walls at rest; v's wall
// levels copied). Catches an axis dropped from one component only, another component's wall values,
// and a wrong level next to a wall.
TEST(Operators, SharpenMatchesAReferenceOnEveryLevelAndComponent) {
  const Grid g(6, 7, 5, 1.5, 2.1, 1.0);  // hx = 0.25, hy = 0.3, hz = 0.2
  const double beta = 0.4, ub = -0.7, ut = 1.3;
  StaggeredVector u(g), out(g);
  unsigned state = 12345;
  auto random = [&state] {
    state = state * 1103515245u + 12345u;
    return static_cast<double>((state >> 8) & 0xffff) / 65536.0 - 0.5;
  };
  for (auto* a : {&u.x, &u.y, &u.z})
    for (double& v : *a) v = random();
  for (int i = 0; i < g.nx; ++i)
    for (int k = 0; k < g.nz; ++k) u.y[g.index(0, i, k)] = u.y[g.index(g.ny, i, k)] = 0.0;  // v = 0 at the walls
  sharpen(g, u, ub, ut, beta, out);
  // f at (j, i, k) with periodic x, z and, beyond the levels, the ghost of the wall value `wb`/`wt`.
  auto at = [&](const RealArray& f, int levels, double wb, double wt, int j, int i, int k) {
    i = (i + g.nx) % g.nx;
    k = (k + g.nz) % g.nz;
    if (j < 0) return 2 * wb - f[g.index(0, i, k)];
    if (j >= levels) return 2 * wt - f[g.index(levels - 1, i, k)];
    return f[g.index(j, i, k)];
  };
  auto reference = [&](const RealArray& f, int levels, double wb, double wt, int j, int i, int k) {
    const double c = f[g.index(j, i, k)];
    const double second = (at(f, levels, wb, wt, j, i + 1, k) - 2 * c + at(f, levels, wb, wt, j, i - 1, k)) +
                          (at(f, levels, wb, wt, j + 1, i, k) - 2 * c + at(f, levels, wb, wt, j - 1, i, k)) +
                          (at(f, levels, wb, wt, j, i, k + 1) - 2 * c + at(f, levels, wb, wt, j, i, k - 1));
    return c - beta * second;
  };
  for (int i = 0; i < g.nx; ++i)
    for (int k = 0; k < g.nz; ++k) {
      for (int j = 0; j < g.ny; ++j) {
        EXPECT_NEAR(out.x[g.index(j, i, k)], reference(u.x, g.ny, ub, ut, j, i, k), 1e-14) << "u " << j;
        EXPECT_NEAR(out.z[g.index(j, i, k)], reference(u.z, g.ny, 0.0, 0.0, j, i, k), 1e-14) << "w " << j;
      }
      for (int j = 1; j < g.ny; ++j)  // interior y-faces: the wall levels are the neighbours' own values
        EXPECT_NEAR(out.y[g.index(j, i, k)], reference(u.y, g.ny + 1, 0.0, 0.0, j, i, k), 1e-14) << "v " << j;
      EXPECT_EQ(out.y[g.index(0, i, k)], 0.0);
      EXPECT_EQ(out.y[g.index(g.ny, i, k)], 0.0);
    }
}
