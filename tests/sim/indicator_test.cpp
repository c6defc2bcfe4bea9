// The indicator field (sim/indicator.hpp). Catches: a wrong sign of the normals or of the Poisson
// right-hand side (I = -1 inside), a wrong free constant (I != 0 outside), a Poisson solver that
// does not invert the divergence of the spread normals (volume off), a y-lattice offset (the
// biconcave cell, flat in y, would lose volume), a wrong mean-mode integration, and capsules whose
// indicators do not add in the viscosity. The sphere's volume to round-off as claimed (1e-12), and
// its position: an off-centre sphere's centroid and I away from the surface against the exact
// shape. Mutation tried by hand: all x lattices of the face grids shifted by h/2
// (sim/face_lattices.cpp; the indicator moves by h/2 in x, its volume unchanged) passes every
// other test here and fails OffCentreSphereSitsWhereTheShapeIs (centroid off by 0.125).
#include "capsflow/sim/indicator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "capsflow/config/loader.hpp"
#include "capsflow/fluid/operators.hpp"
#include "capsflow/fluid/poisson.hpp"
#include "capsflow/sim/capsule.hpp"
#include "capsflow/sim/simulation.hpp"
#include "capsflow/subdivision/surface_geometry.hpp"

using namespace capsflow;

namespace {

std::string fmt_cells(int n) {
  const auto s = std::to_string(n);
  return "grid.cells=[" + s + ", " + s + ", " + s + "]";
}

config::Config box_case(int n, const std::vector<std::string>& extra) {
  std::vector<std::string> o{"domain.size=[8.0, 8.0, 8.0]", fmt_cells(n), "time.t_end=0.1"};
  o.insert(o.end(), extra.begin(), extra.end());
  return config::build(config::builtin_default(o));
}

struct Measured {
  double volume_error;   // sum I h^3 / limit-surface volume - 1
  double centre;         // I at the cell nearest the capsule centre
  double far_outside;    // max |I| beyond 2h outside the bounding sphere
  double far_inside;     // max |I - 1| more than 2h inside the inscribed sphere (when given)
  Vec3 centroid;         // sum x I / sum I
  double min, max;       // over- and undershoot of the raw field
};

// The indicator of the capsule described by `capsule` (centred at c), measured against the exact
// shape: `radius` bounds it, `inner` (0: none) is inscribed.
Measured measure(int n, std::vector<std::string> capsule, double radius, Vec3 c = {}, double inner = 0) {
  capsule.push_back("capsule[0].center=[" + std::to_string(c.x) + ", " + std::to_string(c.y) + ", " +
                    std::to_string(c.z) + "]");
  const auto cfg = box_case(n, capsule);
  const sim::Capsule cap = sim::make_capsule(cfg.capsules[0]);
  const fluid::Grid g(n, n, n, 8.0, 8.0, 8.0);
  sim::IndicatorBuilder b(g, 2);
  fluid::RealArray I(g.size(fluid::Location::centre));
  b.compute(*cap.stencils, cap.x, I);
  std::vector<subdivision::SurfaceJet> jets;
  cap.stencils->evaluate(cap.x, jets);
  const double volume = subdivision::integrate(*cap.stencils, jets).volume;
  Measured m{0, 0, 0, 0, {}, 1e300, -1e300};
  double sum = 0, best = 1e300;
  Vec3 moment;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      for (int k = 0; k < g.nz; ++k) {
        const double v = I[g.index(j, i, k)];
        const Vec3 x{g.x(fluid::Location::centre, i), g.y(fluid::Location::centre, j), g.z(fluid::Location::centre, k)};
        const double r = norm(x - c);
        sum += v;
        moment += v * x;
        m.min = std::min(m.min, v);
        m.max = std::max(m.max, v);
        if (r < best) { best = r; m.centre = v; }
        if (r > radius + 2 * g.hx) m.far_outside = std::max(m.far_outside, std::abs(v));
        if (r < inner - 2 * g.hx) m.far_inside = std::max(m.far_inside, std::abs(v - 1));
      }
  m.volume_error = sum * g.hx * g.hy * g.hz / volume - 1;
  m.centroid = (1.0 / sum) * moment;
  return m;
}

}  // namespace

TEST(NeumannPoisson, InvertsTheDivergenceOfAFaceField) {
  // A face field vanishing on the walls: Lap_h phi = Div_h G must hold to round-off.
  const fluid::Grid g(8, 10, 6, 2.0, 3.0, 1.5);
  fluid::StaggeredVector G(g);
  for (std::size_t q = 0; q < G.x.size(); ++q) G.x[q] = std::sin(0.7 * q) + 0.3;
  for (std::size_t q = g.plane(); q < G.y.size() - g.plane(); ++q) G.y[q] = std::cos(1.3 * q);
  for (std::size_t q = 0; q < G.z.size(); ++q) G.z[q] = std::sin(2.1 * q + 1);
  fluid::RealArray div(g.size(fluid::Location::centre)), phi(div.size());
  fluid::divergence(g, G, div);
  fluid::NeumannPoisson p(g, 1, fluid::Planning::estimate);
  p.solve(div, phi);
  // Lap_h phi = Div_h Grad_h phi, with the wall-normal gradient 0 (gradient() sets the wall levels 0).
  fluid::StaggeredVector grad(g);
  fluid::RealArray lap(div.size());
  fluid::gradient(g, phi, grad);
  fluid::divergence(g, grad, lap);
  double err = 0, scale = 0;
  for (std::size_t q = 0; q < div.size(); ++q) {
    err = std::max(err, std::abs(lap[q] - div[q]));
    scale = std::max(scale, std::abs(div[q]));
  }
  EXPECT_LT(err, 1e-11 * scale);
  double bottom = 0;
  for (std::size_t q = 0; q < g.plane(); ++q) bottom += phi[q];
  EXPECT_NEAR(bottom, 0.0, 1e-11);
}

TEST(Indicator, SphereAndBiconcaveCellAtTwoGridSizes) {
  for (int n : {32, 64}) {
    const Measured s = measure(n, {"capsule[0].level=3"}, 1.0);
    const Measured c = measure(n, {"capsule[0].level=3", "capsule[0].shape=biconcave"}, sim::evans_fung_rim_radius);
    std::printf("%d^3 (h = %.4g): sphere volume error %.3e, I(centre) = %.4f, max |I| beyond 2h %.2e, I in [%.4f, %.4f]\n",
                n, 8.0 / n, s.volume_error, s.centre, s.far_outside, s.min, s.max);
    // The biconcave cell is about 0.3 a thick at its centre, thinner than the kernel (4h) at 32^3,
    // so I there is below 1 (printed, not asserted).
    std::printf("%d^3: biconcave volume error %.3e, I(centre) = %.4f, max |I| beyond 2h %.2e, I in [%.4f, %.4f]\n", n,
                c.volume_error, c.centre, c.far_outside, c.min, c.max);
    // Measured: sphere 1e-14 (the sum of I h^3 is (1/3) sum x_q . n_q dA_q exactly, the kernel
    // reproducing linear functions), biconcave 5.8e-5 at both sizes (-2.3e-4 with its axis along z) (falls with the surface mesh,
    // so the surface quadrature, not the grid); I(centre) within 1e-3 of 1;
    // |I| < 3.2e-3 beyond 2h; the raw I stays within [-0.003, 1.003].
    // The sphere's volume to round-off (1e-12 allows 100 x the measured); the biconcave cell's to
    // its surface quadrature (5.8e-5 measured, 1e-4 allowed).
    EXPECT_LT(std::abs(s.volume_error), 1e-12);
    EXPECT_LT(std::abs(c.volume_error), 1e-4);
    EXPECT_NEAR(s.centre, 1.0, 5e-3);
    EXPECT_LT(s.far_outside, 1e-2);
    EXPECT_LT(c.far_outside, 1e-2);
    EXPECT_GT(s.min, -1e-2);
    EXPECT_LT(s.max, 1.01);
  }
}

TEST(Indicator, OffCentreSphereSitsWhereTheShapeIs) {
  // Catches position errors the volume cannot see (the sum of I is the same for a shifted or a
  // distorted I): a wrong lattice offset or axis in the spreading of G. A unit sphere off the grid
  // nodes in all three directions at 32^3 (h = a/4): its centroid, I more than 2h inside and
  // outside the surface, and I at the cell nearest its centre.
  const Vec3 c{0.37, -0.29, 0.61};
  const Measured s = measure(32, {"capsule[0].level=3"}, 1.0, c, 1.0);
  std::printf("off-centre sphere: centroid (%.2e, %.2e, %.2e) from the centre, max |I - 1| inside %.2e, max |I| outside %.2e, "
              "I(centre) = %.5f, volume error %.2e\n",
              s.centroid.x - c.x, s.centroid.y - c.y, s.centroid.z - c.z, s.far_inside, s.far_outside, s.centre, s.volume_error);
  // Measured: centroid 7e-5 from the centre, |I - 1| < 1.5e-3 inside, |I| < 4.1e-3 outside. A shift
  // by a quarter cell (h/4 = 0.06) is 100 x the centroid tolerance.
  EXPECT_LT(norm(s.centroid - c), 6e-4);
  EXPECT_LT(s.far_inside, 5e-3);
  EXPECT_LT(s.far_outside, 5e-3);
  EXPECT_NEAR(s.centre, 1.0, 5e-3);
  EXPECT_LT(std::abs(s.volume_error), 1e-12);
}

TEST(Indicator, TwoCapsulesAddInTheViscosity) {
  // mu = 1 + (3 - 1) I_a + (5 - 1) I_b: near each centre mu is that capsule's lambda, and the
  // integral of mu - 1 is 2 V_a + 4 V_b (to the indicator's volume error and the clip).
  const auto cfg = box_case(32, {"capsule[0].level=3", "capsule[0].center=[-2.0, 0.0, 0.0]", "capsule[0].viscosity_ratio=3.0",
                                 "capsule[1].level=3", "capsule[1].center=[2.0, 0.0, 0.0]", "capsule[1].viscosity_ratio=5.0"});
  sim::Simulation s(cfg, 2);
  s.step();
  const auto& g = s.grid();
  const auto& mu = s.viscosity().centre;
  const int jc = g.ny / 2, kc = g.nz / 2;
  const int ia = static_cast<int>((-2.0 + g.lx / 2) / g.hx), ib = static_cast<int>((2.0 + g.lx / 2) / g.hx);
  EXPECT_NEAR(mu[g.index(jc, ia, kc)], 3.0, 0.04);
  EXPECT_NEAR(mu[g.index(jc, ib, kc)], 5.0, 0.08);
  EXPECT_NEAR(mu[g.index(jc, g.nx / 2, kc)], 1.0, 0.02);  // midway, 2 a from both surfaces
  double excess = 0;
  for (double m : mu) excess += m - 1;
  excess *= g.hx * g.hy * g.hz;
  const double expected = 2 * s.initial_volumes()[0] + 4 * s.initial_volumes()[1];
  std::printf("integral of mu - 1: %.5f, expected %.5f (relative %.2e); GMRES iterations %d\n", excess, expected,
              excess / expected - 1, s.last_krylov_iterations());
  EXPECT_NEAR(excess / expected, 1.0, 1e-2);
}
