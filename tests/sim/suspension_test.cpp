// Generated suspensions as the simulation builds them. Catches: an
// orientation applied differently from the packer's (the limit surfaces of
// the built capsules would overlap or touch the walls), a rotation about
// the wrong point, and a rotation that changes the shape.
#include <gtest/gtest.h>

#include <cmath>

#include "capsflow/config/loader.hpp"
#include "capsflow/sim/capsule.hpp"
#include "capsflow/subdivision/stencils.hpp"

using namespace capsflow;

namespace {

// Limit-surface points of a capsule at three quadrature points per element.
std::vector<Vec3> limit_samples(const sim::Capsule& c) {
  const subdivision::SurfaceStencils st(c.mesh, subdivision::Evaluation::modified_loop, subdivision::Quadrature::three_point);
  std::vector<subdivision::SurfaceJet> jets;
  st.evaluate(c.x, jets);
  std::vector<Vec3> out;
  for (const auto& j : jets) out.push_back(j.x);
  return out;
}

}  // namespace

TEST(SuspensionCapsules, LimitSurfacesKeepTheGapsOfThePacking) {
  // 10 cells at 16 % in 8 x 4 x 8 (level 2: 960 samples per cell).
  const auto cfg = config::build(config::load_string(
      "[domain]\nsize = [8.0, 4.0, 8.0]\n[grid]\ncells = [32, 32, 32]\n"
      "[suspension]\ncount = 10\nseed = 2\nmin_gap = 0.1\nwall_gap = 0.3\n"
      "[[capsule]]\nshape = \"biconcave\"\nlevel = 2\n",
      "case.toml"));
  std::vector<std::vector<Vec3>> s;
  for (const auto& c : cfg.capsules) s.push_back(limit_samples(sim::make_capsule(c)));
  double nearest = 1e300, wall = 1e300;
  for (std::size_t a = 0; a < s.size(); ++a) {
    for (const Vec3& p : s[a]) wall = std::min(wall, 2.0 - std::abs(p.y));
    for (std::size_t b = a + 1; b < s.size(); ++b) {
      Vec3 dc{cfg.capsules[a].center[0] - cfg.capsules[b].center[0], cfg.capsules[a].center[1] - cfg.capsules[b].center[1],
                cfg.capsules[a].center[2] - cfg.capsules[b].center[2]};  // centre offset, nearest image
      dc.x -= 8 * std::round(dc.x / 8);
      dc.z -= 8 * std::round(dc.z / 8);
      if (norm(dc) > 2 * sim::evans_fung_rim_radius + 0.2) continue;  // too far apart to come within 0.1
      for (const Vec3& p : s[a])
        for (const Vec3& q : s[b]) {
          Vec3 d = p - q;
          d.x -= 8 * std::round(d.x / 8);  // nearest periodic image
          d.z -= 8 * std::round(d.z / 8);
          nearest = std::min(nearest, norm(d));
        }
    }
  }
  EXPECT_GE(nearest, 0.1);
  EXPECT_GE(wall, 0.3);
}

TEST(SuspensionCapsules, OrientationRotatesTheShapeAboutItsCentre) {
  // Biconcave, symmetry axis y (sim/capsule.cpp); a quarter turn about x puts it along z.
  auto cfg = config::build(config::load_string(
      "[domain]\nsize = [8.0, 8.0, 8.0]\n[[capsule]]\nshape = \"biconcave\"\nlevel = 2\ncenter = [1.0, 0.5, -1.0]\n"
      "orientation = [2.0, 0.0, 0.0, 1.5707963267948966]\n",
      "case.toml"));
  const auto rotated = sim::initial_mesh(cfg.capsules[0]);
  cfg.capsules[0].orientation = {0, 0, 1, 0};
  const auto plain = sim::initial_mesh(cfg.capsules[0]);
  ASSERT_EQ(rotated.vertices.size(), plain.vertices.size());
  for (std::size_t i = 0; i < plain.vertices.size(); ++i) {
    const Vec3 p = plain.vertices[i] - Vec3{1.0, 0.5, -1.0}, q = rotated.vertices[i] - Vec3{1.0, 0.5, -1.0};
    EXPECT_NEAR(q.x, p.x, 1e-12);
    EXPECT_NEAR(q.y, -p.z, 1e-12);
    EXPECT_NEAR(q.z, p.y, 1e-12);
  }
}
