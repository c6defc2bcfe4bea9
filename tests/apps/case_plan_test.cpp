// Catches: wrong mesh sizes (the paper's 1280/5120/20480 and 2048/8192/32768
// elements), wrong grid spacing, and set-ups the method cannot resolve that
// pass without a warning.
#include "case_plan.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "capsflow/config/loader.hpp"

using namespace capsflow;
using namespace capsflow::app;
using config::MeshBase;

TEST(Geodesic, ThePapersMeshSizes) {
  EXPECT_EQ(geodesic_elements(MeshBase::icosahedron, 0), 20);
  EXPECT_EQ(geodesic_vertices(MeshBase::icosahedron, 0), 12);
  EXPECT_EQ(geodesic_elements(MeshBase::icosahedron, 3), 1280);
  EXPECT_EQ(geodesic_elements(MeshBase::icosahedron, 4), 5120);
  EXPECT_EQ(geodesic_vertices(MeshBase::icosahedron, 4), 2562);
  EXPECT_EQ(geodesic_elements(MeshBase::icosahedron, 5), 20480);
  EXPECT_EQ(geodesic_elements(MeshBase::octahedron, 0), 8);
  EXPECT_EQ(geodesic_vertices(MeshBase::octahedron, 0), 6);
  EXPECT_EQ(geodesic_elements(MeshBase::octahedron, 4), 2048);
  EXPECT_EQ(geodesic_elements(MeshBase::octahedron, 5), 8192);
  EXPECT_EQ(geodesic_elements(MeshBase::octahedron, 6), 32768);
}

namespace {
CasePlan plan_of(const std::string& text) {
  const auto cfg = config::build(config::load_string(text, "case.toml"));
  return make_plan(cfg);
}
bool has_warning(const CasePlan& p, const std::string& part) {
  for (const auto& w : p.warnings)
    if (w.find(part) != std::string::npos) return true;
  return false;
}
}  // namespace

TEST(CasePlan, DefaultCaseIsClean) {
  const auto cfg = config::build(config::builtin_default());
  const auto p = make_plan(cfg);
  EXPECT_EQ(p.cells, 64 * 64 * 64);
  EXPECT_DOUBLE_EQ(p.spacing[1], 10.0 / 64.0);
  ASSERT_EQ(p.capsules.size(), 1u);
  EXPECT_DOUBLE_EQ(*p.capsules[0].wall_gap, 4.0);
  EXPECT_NEAR(*p.volume_fraction, 4.0 / 3.0 * std::numbers::pi / 1000.0, 1e-15);
  EXPECT_TRUE(p.warnings.empty()) << p.warnings.front();
  const std::string text = describe(cfg, p);
  EXPECT_NE(text.find("5120 elements"), std::string::npos) << text;
  EXPECT_NE(text.find("Ca = 0.3"), std::string::npos) << text;
}

TEST(CasePlan, WarnsAboutUnresolvedSetUps) {
  EXPECT_TRUE(has_warning(plan_of("[[capsule]]\nlevel = 2\n"), "longer than the grid spacing"));
  EXPECT_TRUE(has_warning(plan_of("[domain]\nsize = [10, 2.1, 10]\n[[capsule]]\n"), "from a wall"));
  EXPECT_TRUE(has_warning(plan_of("[grid]\ncells = [64, 32, 64]\n"), "spacings differ"));
  EXPECT_TRUE(has_warning(plan_of("[grid]\ncells = [16, 16, 16]\n"), "fewer than 2 cells"));
}

TEST(CasePlan, VolumeFractionOfBiconcaveCellsFollowsTheLengthScale) {
  // The paper's suspension: 74 cells in 16a x 16a x 4a fill 30 % only with the volume-equivalent
  // radius (74 (4 pi / 3) / 1024 = 0.3027); with a = R0 they would fill 11.4 % (docs/rbc.md).
  std::string cells = "[domain]\nsize = [16.0, 16.0, 4.0]\n";
  std::string rim = cells;
  for (int i = 0; i < 74; ++i) {  // on a 9 x 9 lattice 1.5 a apart in x-y (capsules may not overlap)
    const std::string centre = "center = [" + std::to_string(1.5 * (i % 9 - 4)) + ", " + std::to_string(1.5 * (i / 9 - 4)) + ", 0.0]\n";
    cells += "[[capsule]]\nshape = \"biconcave\"\n" + centre;
    rim += "[[capsule]]\nshape = \"biconcave\"\nlength_scale = \"rim\"\n" + centre;
  }
  // R0 = 1 / 0.721622 carries 6 digits: the volume is 4 pi / 3 to 8e-7.
  EXPECT_NEAR(*plan_of(cells).volume_fraction, 74 * 4.0 / 3.0 * std::numbers::pi / 1024, 1e-6);
  EXPECT_NEAR(*plan_of(rim).volume_fraction, 74 * 1.574049 / 1024, 1e-12);
  const auto p = plan_of("[[capsule]]\nshape = \"ellipsoid\"\naxes = [2, 1, 0.5]\n");
  EXPECT_NEAR(*p.volume_fraction, 4.0 / 3.0 * std::numbers::pi / 1000.0, 1e-15);
}
