// Two capsules in one simulation (the paper's pair set-up, section 3.3).
// Catches: spreading or interpolation that treats the capsules unequally
// (index bugs, a half-cell offset between x and -x), a broken symmetry of the
// grid about the origin, and capsules that influence each other through a bug
// when they are far apart (forces of one applied to the other, a shared buffer).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "capsflow/config/loader.hpp"
#include "capsflow/sim/simulation.hpp"

using namespace capsflow;

namespace {

config::Config pair_case(const std::vector<std::string>& extra) {
  std::vector<std::string> o{"capsule[0].level=3", "capsule[1].level=3"};
  o.insert(o.end(), extra.begin(), extra.end());
  return config::build(config::builtin_default(o));
}

}  // namespace

TEST(PairSimulation, SymmetricUnderRotationByPiAboutZ) {
  // Capsules at (-2, 0.5, 0) and (2, -0.5, 0): rotating by pi about z maps the set-up, the
  // shear flow and the centred MAC grid onto themselves, so c1(t) = R c0(t) with
  // R (x, y, z) = (-x, -y, z). Not bitwise: the icosahedral mesh of capsule 1 is that of
  // capsule 0 rotated only up to a permutation of its vertices, so sums run in another order,
  // and the FFTs are not symmetric in rounding. Measured: ~1e-15 a after 8 steps.
  const auto cfg = pair_case({"domain.size=[12.0, 6.0, 6.0]", "grid.cells=[48, 24, 24]", "time.t_end=0.5",
                              "capsule[0].center=[-2.0, 0.5, 0.0]", "capsule[1].center=[2.0, -0.5, 0.0]"});
  ASSERT_EQ(cfg.capsules.size(), 2u);
  sim::Simulation s(cfg, 2);
  double worst = 0;
  for (int k = 0; k < 8; ++k) {
    s.step();
    const auto rows = s.capsule_rows();
    const Vec3 c0 = rows[0].shape.centroid, c1 = rows[1].shape.centroid;
    worst = std::max({worst, std::abs(c0.x + c1.x), std::abs(c0.y + c1.y), std::abs(c0.z - c1.z),
                      std::abs(rows[0].shape.D - rows[1].shape.D)});
  }
  const auto rows = s.capsule_rows();
  std::printf("after %ld steps: c0 = (%.15f, %.15f, %.3e), worst asymmetry %.3e\n", s.steps(), rows[0].shape.centroid.x,
              rows[0].shape.centroid.y, rows[0].shape.centroid.z, worst);
  EXPECT_GT(rows[0].shape.centroid.x, -2.0);  // it did move with the flow
  EXPECT_LT(worst, 1e-12);
}

TEST(PairSimulation, FarApartCapsulesBehaveLikeSingleOnes) {
  // Capsules at (-4, 1, 0) and (4, -1, 0) in a 16 x 6 x 8 box: 8 a apart (also through the
  // periodic boundary). Capsule 0 must match a single capsule at (-4, 1, 0) in the same box:
  // D to 5e-4 (0.25 %) and the centroid velocity to 1.5 %, and move at about the local shear
  // velocity u = y = 1 (5 %, the allowance of the coarse single-capsule test,
  // tests/sim/simulation_test.cpp). Measured at t = 0.5: D 0.203425 vs 0.203271, u 1.0112 vs
  // 1.0208 (0.94 %). The walls do not screen the partner completely: between two walls the
  // far field of a particle is a quasi-two-dimensional flow that decays algebraically (Liron &
  // Mochon 1976), and the partner's periodic z images add up (with Lz = 16 the velocity
  // difference is 0.72 %, the D difference 3e-5). A bug that mixes the capsules' forces or
  // buffers gives differences of order one.
  const std::vector<std::string> box{"domain.size=[16.0, 6.0, 8.0]", "grid.cells=[64, 24, 32]", "time.t_end=0.5"};
  auto with = [&](std::vector<std::string> more) {
    more.insert(more.begin(), box.begin(), box.end());
    return more;
  };
  const auto pair = pair_case(with({"capsule[0].center=[-4.0, 1.0, 0.0]", "capsule[1].center=[4.0, -1.0, 0.0]"}));
  const auto single = config::build(config::builtin_default(with({"capsule[0].level=3", "capsule[0].center=[-4.0, 1.0, 0.0]"})));
  sim::Simulation a(pair, 2), b(single, 2);
  while (a.steps() < a.total_steps()) a.step();
  while (b.steps() < b.total_steps()) b.step();
  const auto ra = a.capsule_rows()[0].shape, rb = b.capsule_rows()[0].shape;
  const double ua = (ra.centroid.x + 4.0) / a.time(), ub = (rb.centroid.x + 4.0) / b.time();
  std::printf("pair: D = %.6f, theta = %.6f, u = %.6f; single: D = %.6f, theta = %.6f, u = %.6f (t = %.3f)\n", ra.D,
              ra.theta, ua, rb.D, rb.theta, ub, a.time());
  EXPECT_NEAR(ra.D, rb.D, 5e-4);
  EXPECT_NEAR(ra.theta, rb.theta, 5e-3);  // [rad]
  EXPECT_NEAR(ua, ub, 0.015);
  EXPECT_NEAR(ua, 1.0, 0.05);
  EXPECT_GT(ra.D, 0.05);  // it did deform
}
