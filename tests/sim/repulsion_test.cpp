// Short-range repulsion between membranes and from the walls (sim/repulsion.hpp).
// Catches: a push in the wrong direction (towards the other capsule or the
// wall), a force on capsules farther apart than the range (it must add exactly
// nothing there, so that runs without close approaches keep their bits), a
// total push that is not the integral of the traction law over the contact
// patch (wrong areas, wrong gap, a missing factor), a pair whose two pushes do
// not balance, a missed periodic image, and results that depend on the thread
// count beyond round-off. The wall push per control point against the law at
// wall_range != range (mutation tried by hand: push_from_walls evaluating the
// law at range instead of wall_range fails WallPushIsTheLawAtWallRangeTimesTheControlPointArea).
#include "capsflow/sim/repulsion.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "capsflow/config/loader.hpp"

using namespace capsflow;

namespace {

constexpr double Lx = 12, Ly = 8, Lz = 12;

sim::Capsule sphere_at(Vec3 c, int level = 3) {
  const auto cfg = config::build(config::builtin_default({fmt::format("capsule[0].level={}", level)}));
  config::CapsuleConfig cc = cfg.capsules[0];
  cc.center = {c.x, c.y, c.z};
  return sim::make_capsule(cc);
}

config::RepulsionConfig law(double strength, double range) {
  config::RepulsionConfig r;
  r.strength = strength;
  r.range = range;
  return r;
}

// The membrane forces of every capsule (the repulsion reads their jets), then
// the repulsion alone: returns each capsule's added force per control point.
std::vector<std::vector<Vec3>> pushes(sim::Repulsion& rep, std::vector<sim::Capsule>& caps) {
  std::vector<std::vector<Vec3>> before;
  for (auto& c : caps) {
    c.forces->compute(c.x, c.F);
    before.push_back(c.F);
  }
  rep.add(caps);
  std::vector<std::vector<Vec3>> added(caps.size());
  for (std::size_t k = 0; k < caps.size(); ++k)
    for (std::size_t i = 0; i < caps[k].F.size(); ++i) added[k].push_back(caps[k].F[i] - before[k][i]);
  return added;
}

Vec3 total(const std::vector<Vec3>& f) {
  Vec3 s;
  for (const auto& v : f) s += v;
  return s;
}

// The exact total push on a unit sphere from a unit sphere at centre distance
// 2 + gap: integral over the first sphere of P(|p - c_B| - 1) along (p - c_B)/|p - c_B|,
// axisymmetric (polar angle t about the line of centres), by the midpoint rule.
double exact_push(double strength, double range, double gap) {
  const double c = 2.0 + gap;
  double sum = 0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    const double t = (k + 0.5) * (0.6 / n);  // the patch lies within t < 0.6 for the ranges used
    const double px = std::cos(t), pr = std::sin(t);  // the point, B's centre at (c, 0)
    const double dx = px - c, dist = std::hypot(dx, pr);
    const double P = sim::repulsion_traction(strength, range, dist - 1.0);
    sum += P * (-dx / dist) * 2 * std::numbers::pi * pr * (0.6 / n);
  }
  return sum;
}

}  // namespace

TEST(Repulsion, TractionLawIsC1AtTheRangeAndBoundedInOverlap) {
  EXPECT_EQ(sim::repulsion_traction(10, 0.2, 0.2), 0.0);
  EXPECT_EQ(sim::repulsion_traction(10, 0.2, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(sim::repulsion_traction(10, 0.2, 0.1), 2.5);
  EXPECT_DOUBLE_EQ(sim::repulsion_traction(10, 0.2, 0.0), 10.0);
  EXPECT_DOUBLE_EQ(sim::repulsion_traction(10, 0.2, -0.3), 10.0);
  const double e = 1e-6;  // slope -> 0 at the range: no kick when a point enters it
  EXPECT_LT(sim::repulsion_traction(10, 0.2, 0.2 - e) / e, 1e-3);
}

TEST(Repulsion, FarApartAddsExactlyNothing) {
  std::vector<sim::Capsule> caps;
  caps.push_back(sphere_at({-1.2, 0, 0}));
  caps.push_back(sphere_at({1.2, 0, 0}));  // gap 0.4 > range 0.25
  sim::Repulsion rep(law(10, 0.25), 0.25, Lx, Ly, Lz, 0.5);
  const auto added = pushes(rep, caps);
  for (const auto& cap : added)
    for (const auto& f : cap) EXPECT_EQ(norm(f), 0.0);
  EXPECT_EQ(rep.pushed_points(), 0);
}

TEST(Repulsion, PairPushIsTheIntegralOfTheLawAndBalances) {
  const double strength = 10, range = 0.25, gap = 0.08;
  std::vector<sim::Capsule> caps;
  caps.push_back(sphere_at({-1 - gap / 2, 0, 0}));
  caps.push_back(sphere_at({1 + gap / 2, 0, 0}));
  sim::Repulsion rep(law(strength, range), 0.25, Lx, Ly, Lz, 0.5);
  const auto added = pushes(rep, caps);
  const Vec3 f0 = total(added[0]), f1 = total(added[1]);
  const double exact = exact_push(strength, range, gap);
  fmt::print("push on capsule 0: ({:.5f}, {:.2e}, {:.2e}), on 1: {:.5f}; exact {:.5f}; {} points\n", f0.x, f0.y, f0.z,
             f1.x, exact, rep.pushed_points());
  // The force on the fluid at capsule 0 points away from capsule 1 (-x).
  EXPECT_LT(f0.x, 0);
  EXPECT_GT(f1.x, 0);
  // 1280 elements, control points slightly outside the limit surface (they see a gap about
  // 0.01 a wider than the limit surfaces'): 6.5 % low measured, 10 % allowed.
  EXPECT_NEAR(-f0.x, exact, 0.10 * exact);
  EXPECT_NEAR(f0.x + f1.x, 0.0, 1e-12 * exact);      // mirror-symmetric set-up: exact balance
  // Along the line of centres, up to the sampling: the nearest sample lies up to rho = 0.09 a
  // beside the foot of a point, its normal tilted by up to rho / R, and the tilts cancel only on
  // average over the patch (1.4 % measured).
  EXPECT_LT(std::hypot(f0.y, f0.z), 0.03 * exact);
  EXPECT_NEAR(rep.force_on()[0], -f0.x, 0.05 * exact);
}

TEST(Repulsion, PeriodicImageAcrossTheBoundaryInX) {
  const double gap = 0.1;
  std::vector<sim::Capsule> caps;
  caps.push_back(sphere_at({-Lx / 2 + 1 + gap / 2, 0, 0}));
  caps.push_back(sphere_at({Lx / 2 - 1 - gap / 2, 0, 0}));  // its image at -Lx/2 - 1 - gap/2
  sim::Repulsion rep(law(10, 0.25), 0.25, Lx, Ly, Lz, 0.5);
  const auto added = pushes(rep, caps);
  EXPECT_GT(total(added[0]).x, 0);  // pushed away from the image on its left
  EXPECT_LT(total(added[1]).x, 0);
  // Markers are not wrapped: the same pair with capsule 1 three periods further on (and one in z).
  std::vector<sim::Capsule> far;
  far.push_back(sphere_at({-Lx / 2 + 1 + gap / 2, 0, 0}));
  far.push_back(sphere_at({3 * Lx + Lx / 2 - 1 - gap / 2, 0, -Lz}));
  const auto moved = pushes(rep, far);
  EXPECT_NEAR(total(moved[0]).x, total(added[0]).x, 1e-9 * total(added[0]).x);
}

TEST(Repulsion, WallPushesInwardOnlyWithinItsRange) {
  const double layer = 0.5, range = 0.25;
  // Upper wall at y = 4; kernel layer edge at 3.5; the sphere's top control point at 3.4 (gap -0.1: inside the range).
  std::vector<sim::Capsule> caps;
  caps.push_back(sphere_at({0, 2.4, 0}));
  sim::Repulsion rep(law(10, range), 0.25, Lx, Ly, Lz, layer);
  const auto added = pushes(rep, caps);
  const Vec3 f = total(added[0]);
  EXPECT_LT(f.y, 0);  // force on the fluid (and the capsule) towards the centre
  EXPECT_LT(std::hypot(f.x, f.z), 1e-9 * std::abs(f.y));
  for (std::size_t i = 0; i < caps[0].x.size(); ++i)
    if (caps[0].x[i].y < 3.5 - range) {
      EXPECT_EQ(norm(added[0][i]), 0.0);
    }
  // The lower wall, mirrored.
  std::vector<sim::Capsule> low;
  low.push_back(sphere_at({0, -2.4, 0}));
  EXPECT_NEAR(total(pushes(rep, low)[0]).y, -f.y, 1e-9 * std::abs(f.y));
}

TEST(Repulsion, WallPushIsTheLawAtWallRangeTimesTheControlPointArea) {
  // wall_range (0.4) != range (0.1): each control point's push is A_p P(d; wall_range), d its distance
  // to the layer edge, A_p a third of its control triangles; the total is the integral of the law over
  // the sphere.
  const double layer = 0.5, strength = 10, range = 0.1, wall_range = 0.4, yc = 2.45;
  std::vector<sim::Capsule> caps;
  caps.push_back(sphere_at({0.3, yc, -0.2}));
  config::RepulsionConfig cfg = law(strength, range);
  cfg.wall_range = wall_range;
  sim::Repulsion rep(cfg, 0.25, Lx, Ly, Lz, layer);
  ASSERT_EQ(rep.wall_range(), wall_range);
  const auto added = pushes(rep, caps);
  const auto& x = caps[0].x;
  std::vector<double> area(x.size(), 0.0);
  for (const auto& f : caps[0].mesh.faces)
    for (int k = 0; k < 3; ++k) area[f[k]] += norm(cross(x[f[1]] - x[f[0]], x[f[2]] - x[f[0]])) / 6;
  const double edge = Ly / 2 - layer;
  int pushed = 0, beyond_range = 0;
  double sum = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double d = edge - x[i].y, expected = area[i] * strength * (d < wall_range ? std::pow(1 - d / wall_range, 2) : 0.0);
    EXPECT_NEAR(added[0][i].y, -expected, 1e-12 * strength) << "control point " << i << " at gap " << d;
    EXPECT_EQ(added[0][i].x, 0.0);
    EXPECT_EQ(added[0][i].z, 0.0);
    if (expected > 0) ++pushed;
    if (d > range && d < wall_range) ++beyond_range;
    sum += expected;
  }
  EXPECT_EQ(rep.pushed_points(), pushed);
  EXPECT_GT(beyond_range, 10);  // points that a wall law at `range` would miss
  // The surface integral, sphere y = yc + cos t: 2 pi int P(edge - yc - cos t) sin t dt. The control
  // points lie slightly outside the limit surface (smaller gaps) on a control net of a little less
  // area than the sphere; the two nearly cancel (0.5 % low measured, 3 % allowed).
  double exact = 0;
  const int n = 100000;
  for (int k = 0; k < n; ++k) {
    const double t = (k + 0.5) * std::numbers::pi / n;
    exact += sim::repulsion_traction(strength, wall_range, edge - yc - std::cos(t)) * 2 * std::numbers::pi *
             std::sin(t) * std::numbers::pi / n;
  }
  const double total_push = -total(added[0]).y;
  std::printf("wall push %.5f, sum of A_p P %.5f, surface integral %.5f (%d points)\n", total_push, sum, exact, pushed);
  EXPECT_NEAR(total_push, exact, 0.03 * exact);
  EXPECT_NEAR(rep.force_on()[0], total_push, 1e-12 * total_push);
}

TEST(Repulsion, ThreadCountChangesNothing) {
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    std::vector<sim::Capsule> caps;
    caps.push_back(sphere_at({-1.03, 0.02, 0}));
    caps.push_back(sphere_at({1.04, -0.01, 0.03}));
    caps.push_back(sphere_at({0.0, 2.05, 0.1}));
    sim::Repulsion rep(law(10, 0.25), 0.25, Lx, Ly, Lz, 0.5);
    return pushes(rep, caps);
  };
  const auto one = run(1), two = run(2);
  for (std::size_t k = 0; k < one.size(); ++k)
    for (std::size_t i = 0; i < one[k].size(); ++i) {
      EXPECT_EQ(one[k][i].x, two[k][i].x);
      EXPECT_EQ(one[k][i].y, two[k][i].y);
      EXPECT_EQ(one[k][i].z, two[k][i].z);
    }
}
