// Contact detection between capsules (sim/contact.hpp). Catches: a gap that is
// wrong by more than the sampling accuracy, an overlap that is not detected
// (or a sign error that reports it as a gap), a missed periodic image in x or
// z (also for markers several periods away, the simulation does not wrap
// them), far pairs that are measured or listed, and a nearest-sample search
// whose bin rings stop too early.
#include "capsflow/sim/contact.hpp"

#include <array>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <random>

#include <fmt/format.h>

#include "capsflow/config/loader.hpp"

using namespace capsflow;

namespace {

sim::Capsule sphere_at(Vec3 c, int level = 3) {
  const auto cfg = config::build(config::builtin_default({fmt::format("capsule[0].level={}", level)}));
  config::CapsuleConfig cc = cfg.capsules[0];
  cc.center = {c.x, c.y, c.z};
  return sim::make_capsule(cc);
}

// Covering radius rho of the samples (one per element, at the barycentre): the farthest a
// point of the surface is from a sample, e / sqrt(3) for elements of edge e (area sqrt(3)/4 e^2,
// total area ~ 4 pi). Offsets of up to rho of the samples from the true closest points make the
// estimate err by at most about rho^2 / (2R) low and rho^2 / R high (sim/contact.hpp).
double covering_radius(int level) {
  const double area = 4 * std::numbers::pi / (20.0 * std::pow(4.0, level));
  return std::sqrt(4 * area / std::sqrt(3.0)) / std::sqrt(3.0);
}

// Smallest and largest distance of a capsule's limit-surface samples from its centre:
// the limit surface of the geodesic control mesh lies slightly inside the unit sphere.
std::pair<double, double> limit_radius(const sim::Capsule& cap, const Vec3& centre) {
  std::vector<subdivision::SurfaceJet> jets;
  cap.stencils->evaluate(cap.x, jets);
  double lo = 1e300, hi = 0;
  for (const auto& j : jets) {
    lo = std::min(lo, norm(j.x - centre));
    hi = std::max(hi, norm(j.x - centre));
  }
  return {lo, hi};
}

std::vector<sim::Capsule> two(Vec3 a, Vec3 b, int level = 3) {
  std::vector<sim::Capsule> v;
  v.push_back(sphere_at(a, level));
  v.push_back(sphere_at(b, level));
  return v;
}

}  // namespace

TEST(Contact, GapBetweenTwoSpheresAtAKnownDistance) {
  // Centres 2.5 a apart along a diagonal of the shear plane: gap = 2.5 - 2 R. With 1280 elements
  // the sample spacing is s ~ 0.1 a, and the nearest-sample estimate may be low by s^2/(8R) ~ 1.3e-3.
  for (int level : {3, 4}) {
    const Vec3 d = 2.5 * normalized(Vec3{1.0, 0.6, 0.3});
    const auto caps = two(-0.5 * d, 0.5 * d, level);
    const auto [r_lo, r_hi] = limit_radius(caps[0], -0.5 * d);
    sim::ContactFinder finder(20.0, 20.0, 1.0);
    const auto start = std::chrono::steady_clock::now();
    const auto& pairs = finder.measure(caps);
    std::printf("level %d: one measurement %.1f ms (printed, not asserted)\n", level,
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    ASSERT_EQ(pairs.size(), 1u);
    const double rho2 = std::pow(covering_radius(level), 2);
    std::printf("level %d: gap %.6f, 2.5 - 2R in [%.6f, %.6f], rho^2 = %.2e\n", level, pairs[0].gap, 2.5 - 2 * r_hi,
                2.5 - 2 * r_lo, rho2);
    EXPECT_GT(pairs[0].gap, 2.5 - 2 * r_hi - 0.5 * rho2);
    EXPECT_LT(pairs[0].gap, 2.5 - 2 * r_lo + rho2);
    EXPECT_EQ(pairs[0].a, 0);
    EXPECT_EQ(pairs[0].b, 1);
  }
}

TEST(Contact, OverlapIsANegativeGap) {
  // Centres 1.8 a apart: the membranes interpenetrate by about 0.2 a.
  const auto caps = two({-0.9, 0.0, 0.0}, {0.9, 0.0, 0.0});
  const auto [r_lo, r_hi] = limit_radius(caps[0], {-0.9, 0.0, 0.0});
  sim::ContactFinder finder(20.0, 20.0, 1.0);
  const auto& pairs = finder.measure(caps);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_LT(pairs[0].gap, 0.0);
  EXPECT_GT(pairs[0].gap, 1.8 - 2 * r_hi - 0.5 * std::pow(covering_radius(3), 2));
  EXPECT_LT(pairs[0].gap, 1.8 - 2 * r_lo + std::pow(covering_radius(3), 2));
}

TEST(Contact, PeriodicImageAcrossXAndZ) {
  // Lx = Lz = 10: centres at x = -3.75 and +3.75 are 7.5 apart directly but 2.5 apart through
  // the boundary at x = +-5; the same in z, and with the second capsule four periods away
  // (unwrapped markers).
  const double L = 10.0;
  for (const Vec3 b : {Vec3{3.75, 0.0, 0.0}, Vec3{3.75 + 4 * L, 0.0, 0.0}}) {
    const auto caps = two({-3.75, 0.0, 0.0}, b);
    sim::ContactFinder finder(L, L, 1.0);
    const auto& pairs = finder.measure(caps);
    ASSERT_EQ(pairs.size(), 1u) << "x image missed for b.x = " << b.x;
    const auto [r_lo, r_hi] = limit_radius(caps[0], {-3.75, 0.0, 0.0});
    EXPECT_GT(pairs[0].gap, 2.5 - 2 * r_hi - 0.5 * std::pow(covering_radius(3), 2));
    EXPECT_LT(pairs[0].gap, 2.5 - 2 * r_lo + std::pow(covering_radius(3), 2));
    EXPECT_NEAR(std::abs(pairs[0].shift.x), (b.x > 10 ? 5 : 1) * L, 1e-12);
  }
  const auto caps = two({0.0, 0.0, -4.2}, {0.0, 0.0, 4.2});  // 1.6 apart through z = +-5: overlap
  sim::ContactFinder finder(L, L, 1.0);
  const auto& pairs = finder.measure(caps);
  ASSERT_EQ(pairs.size(), 1u) << "z image missed";
  EXPECT_LT(pairs[0].gap, 0.0);
  EXPECT_NEAR(pairs[0].shift.z, -L, 1e-12);  // b's image at z = 4.2 - 10
}

TEST(Contact, FarPairsAreNotListed) {
  // Three spheres on a line 2.4 a apart: neighbours (gap ~ 0.4) are listed, the outer pair
  // (gap ~ 2.8, beyond range = 1) is not; nor are two spheres 5 a apart.
  std::vector<sim::Capsule> caps;
  for (double x : {-2.4, 0.0, 2.4}) caps.push_back(sphere_at({x, 0.0, 0.0}));
  sim::ContactFinder finder(30.0, 30.0, 1.0);
  const auto& pairs = finder.measure(caps);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].a, 0);
  EXPECT_EQ(pairs[0].b, 1);
  EXPECT_EQ(pairs[1].a, 1);
  EXPECT_EQ(pairs[1].b, 2);
  EXPECT_TRUE(finder.measure(two({-2.5, 0.0, 0.0}, {2.5, 0.0, 0.0})).empty());
}

TEST(Contact, NearestSampleMatchesBruteForce) {
  // The ring search over bins against a scan of all samples, for points inside, on and
  // outside the surface's box and within or beyond the reach.
  const auto cap = sphere_at({0.3, -0.2, 0.1});
  std::vector<subdivision::SurfaceJet> jets;
  cap.stencils->evaluate(cap.x, jets);
  sim::SurfaceSamples s;
  s.assign(*cap.stencils, jets);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.5, 2.5), shell(0.9, 1.15);
  // Reaches below one bin (0.2 a here), of a few bins and beyond the box; half the points in a
  // shell around the surface, where the column and z pruning decide which samples are looked at.
  for (int k = 0; k < 8000; ++k) {
    Vec3 p{u(rng), u(rng), u(rng)};
    if (k % 2 == 1) p = Vec3{0.3, -0.2, 0.1} + (shell(rng) / norm(p)) * p;
    const double reach = std::array<double, 4>{0.05, 0.3, 0.8, 5.0}[(k / 2) % 4];
    double d2 = 0;
    const int q = s.nearest(p, reach, d2);
    int brute = -1;
    double best = reach * reach;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const Vec3 r = p - s.x[i];
      if (dot(r, r) < best) {
        best = dot(r, r);
        brute = static_cast<int>(i);
      }
    }
    ASSERT_EQ(q, brute) << "point " << k << ", reach " << reach;
    if (q >= 0) {
      ASSERT_EQ(d2, best) << "point " << k;
    }
  }
}

TEST(Contact, PeriodicLatticeOfSeventyFiveCapsules) {
  // 5 x 3 x 5 spheres (80 elements, to keep the set-up short) 2.4 a apart in a 12 x (walls) x 12 box, periodic in x and z:
  // every capsule has its lattice neighbours 0.4 a away (through the boundary too), the diagonal
  // ones 1.39 a (beyond range = 1). Expected pairs: 75 along x, 75 along z, 50 along y.
  // Catches missed or doubled images in a crowd, and is the suspension-sized cost check
  // (the time of one measurement is printed, not asserted).
  std::vector<sim::Capsule> caps;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 5; ++k) caps.push_back(sphere_at({-4.8 + 2.4 * i, -2.4 + 2.4 * j, -4.8 + 2.4 * k}, 1));
  sim::ContactFinder finder(12.0, 12.0, 1.0);
  const auto start = std::chrono::steady_clock::now();
  const auto& pairs = finder.measure(caps);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  std::printf("75 capsules, 80 elements each: %zu pairs in %.1f ms\n", pairs.size(), ms);
  EXPECT_EQ(pairs.size(), 200u);
  const auto [r_lo, r_hi] = limit_radius(caps[0], {-4.8, -2.4, -4.8});
  const double rho2 = std::pow(covering_radius(1), 2);
  for (const auto& p : pairs) {
    EXPECT_GT(p.gap, 2.4 - 2 * r_hi - 0.5 * rho2) << p.a << "-" << p.b;
    EXPECT_LT(p.gap, 2.4 - 2 * r_lo + rho2) << p.a << "-" << p.b;
  }
}
