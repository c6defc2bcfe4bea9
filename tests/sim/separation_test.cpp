// Kinematic non-overlap (sim/separation.hpp).
// Catches: a displacement in the wrong direction (it would close the gap), a gap that is not
// restored to min_gap between the limit surfaces (wrong factor 1/2, wrong weights, a missing
// sweep), any change to capsules farther apart than min_gap (it must be exactly nothing, so
// that runs without close approaches keep their bits), a missed periodic image, control points
// left inside a wall's kernel layer, and results that depend on the thread count.
#include "capsflow/sim/separation.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <fmt/format.h>

#include "capsflow/config/loader.hpp"
#include "capsflow/sim/contact.hpp"

using namespace capsflow;

namespace {

constexpr double Lx = 12, Ly = 8, Lz = 12, layer = 0.25;

sim::Capsule sphere_at(Vec3 c, int level = 3) {
  const auto cfg = config::build(config::builtin_default({fmt::format("capsule[0].level={}", level)}));
  config::CapsuleConfig cc = cfg.capsules[0];
  cc.center = {c.x, c.y, c.z};
  return sim::make_capsule(cc);
}

config::CorrectionConfig gaps(double min_gap, double wall_gap, int sweeps = 4) {
  config::CorrectionConfig c;
  c.min_gap = min_gap;
  c.wall_gap = wall_gap;
  c.sweeps = sweeps;
  return c;
}

// The smallest gap between the limit surfaces of capsules 0 and 1 (sim/contact.hpp, independent
// of the separation's own measurement), nearest periodic image.
double measured_gap(const std::vector<sim::Capsule>& caps) {
  sim::ContactFinder finder(Lx, Lz, 1.0);
  const auto& pairs = finder.measure(caps);
  return pairs.empty() ? 1.0 : pairs[0].gap;
}

Vec3 centroid(const std::vector<Vec3>& x) {
  Vec3 s;
  for (const auto& p : x) s += p;
  return s / static_cast<double>(x.size());
}

}  // namespace

TEST(Separation, RestoresTheSmallestGapAndPushesApart) {
  // The limit surface of the level-3 sphere has radius 0.990 (its control points lie on the unit
  // sphere), so centres 2 + s apart leave a gap of about s + 0.019.
  for (double gap : {0.01, -0.07}) {  // close, and overlapping
    std::vector<sim::Capsule> caps;
    caps.push_back(sphere_at({0, 0, 0}));
    caps.push_back(sphere_at({2.0 + gap, 0, 0}));
    ASSERT_NEAR(measured_gap(caps), gap + 0.019, 0.005);
    sim::Separation sep(gaps(0.1, 0.0), 0.125, Lx, Ly, Lz, layer);
    sep.apply(caps);
    EXPECT_GT(sep.moved_points(), 0);
    // Within the sampling error of the gap measurement (0.002-0.004 a at 1280 elements).
    EXPECT_GT(measured_gap(caps), 0.1 - 0.01) << "initial gap " << gap;
    // Apart along x, equally, and sideways only by the asymmetry of the samples (4e-5 of the push).
    const Vec3 c0 = centroid(caps[0].x), c1 = centroid(caps[1].x);
    EXPECT_LT(c0.x, 0.0);
    EXPECT_GT(c1.x, 2.0 + gap);
    EXPECT_NEAR(c0.x + (c1.x - 2.0 - gap), 0.0, 1e-6 * std::abs(c0.x));
    EXPECT_LT(std::abs(c0.y) + std::abs(c0.z), 1e-3 * std::abs(c0.x));
    // The recorded shift is the centroid's.
    EXPECT_NEAR(sep.cumulative_shift()[0].x, c0.x, 1e-14);
  }
}

TEST(Separation, ChangesNothingBeyondTheGap) {
  std::vector<sim::Capsule> caps;
  caps.push_back(sphere_at({0, 0, 0}));
  caps.push_back(sphere_at({2.12, 0.3, 0}));
  const auto before0 = caps[0].x, before1 = caps[1].x;
  sim::Separation sep(gaps(0.1, 0.1), 0.125, Lx, Ly, Lz, layer);
  sep.apply(caps);
  EXPECT_EQ(sep.moved_points(), 0);
  EXPECT_EQ(caps[0].x, before0);
  EXPECT_EQ(caps[1].x, before1);
}

TEST(Separation, SeesPeriodicImages) {
  // Capsule 1 three periods to the right of the image that touches capsule 0 across x = Lx/2.
  std::vector<sim::Capsule> caps;
  caps.push_back(sphere_at({0.5 * Lx - 1.0, 0, 0}));
  caps.push_back(sphere_at({-0.5 * Lx + 1.02 + 3 * Lx, 0, 0}));
  sim::Separation sep(gaps(0.1, 0.0), 0.125, Lx, Ly, Lz, layer);
  sep.apply(caps);
  EXPECT_GT(sep.moved_points(), 0);
  EXPECT_LT(centroid(caps[0].x).x, 0.5 * Lx - 1.0);                 // pushed left, away from the image
  EXPECT_GT(centroid(caps[1].x).x, -0.5 * Lx + 1.02 + 3 * Lx);       // pushed right
  EXPECT_GT(measured_gap(caps), 0.09);
}

TEST(Separation, KeepsControlPointsOffTheWallLayer) {
  const double edge = 0.5 * Ly - layer;  // |y| the kernel may not pass
  std::vector<sim::Capsule> caps;
  caps.push_back(sphere_at({0, edge - 1.02, 0}));  // its top control points within wall_gap = 0.05 of the layer
  caps.push_back(sphere_at({0, -edge + 0.98, 0}));  // its bottom ones inside the layer
  sim::Separation sep(gaps(0.0, 0.05), 0.125, Lx, Ly, Lz, layer);
  sep.apply(caps);
  double top = -1e9, bottom = 1e9;
  for (const auto& p : caps[0].x) top = std::max(top, p.y);
  for (const auto& p : caps[1].x) bottom = std::min(bottom, p.y);
  EXPECT_NEAR(top, edge - 0.05, 1e-12);
  EXPECT_NEAR(bottom, -edge + 0.05, 1e-12);
}

TEST(Separation, SameResultForOneAndTwoThreads) {
  std::vector<std::vector<Vec3>> result[2];
  for (int t = 1; t <= 2; ++t) {
    omp_set_num_threads(t);
    std::vector<sim::Capsule> caps;
    caps.push_back(sphere_at({0, 0, 0}, 2));
    caps.push_back(sphere_at({2.02, 0.3, 0}, 2));
    caps.push_back(sphere_at({0.2, 2.03, 0.1}, 2));
    sim::Separation sep(gaps(0.1, 0.1), 0.125, Lx, Ly, Lz, layer);
    sep.apply(caps);
    for (const auto& c : caps) result[t - 1].push_back(c.x);
  }
  EXPECT_EQ(result[0], result[1]);
}
