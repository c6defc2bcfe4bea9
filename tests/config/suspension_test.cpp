// [suspension] -> [[capsule]] at build time. Catches: a resolved config that
// is not self-contained (reloading config.toml must give the same capsules
// and fingerprint, and must not pack again), a template whose center or
// orientation would be silently overwritten, a wall gap inside the IB
// kernel, and an impossible target that is not refused.
#include <gtest/gtest.h>

#include "capsflow/config/config.hpp"
#include "capsflow/config/loader.hpp"
#include "capsflow/core/error.hpp"

using namespace capsflow;
using namespace capsflow::config;

namespace {
const char* small =
    "[domain]\nsize = [8.0, 4.0, 8.0]\n[grid]\ncells = [32, 32, 32]\n"
    "[suspension]\ncount = 6\nseed = 3\n"
    "[[capsule]]\nshape = \"biconcave\"\nlevel = 1\n";

std::string message(const std::string& text) {
  try {
    build(load_string(text, "case.toml"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Suspension, ExpandsIntoCapsulesAndTheResolvedFileStandsAlone) {
  const Config cfg = build(load_string(small, "case.toml"));
  ASSERT_EQ(cfg.capsules.size(), 6u);
  EXPECT_EQ(cfg.suspension.count, 0);  // what config.toml says: do not pack again
  for (const auto& c : cfg.capsules) {
    EXPECT_EQ(c.shape, Shape::biconcave);
    EXPECT_EQ(c.level, 1);
  }
  EXPECT_NE(cfg.capsules[0].center, cfg.capsules[1].center);
  const std::string toml = cfg.resolved.to_toml();
  EXPECT_NE(toml.find("generated the 6 [[capsule]] tables"), std::string::npos) << toml;
  const Config again = build(load_string(toml, "config.toml"));
  EXPECT_EQ(again.resolved.fingerprint(), cfg.resolved.fingerprint());
  EXPECT_EQ(again.resolved.continuation_fingerprint(), cfg.resolved.continuation_fingerprint());
  ASSERT_EQ(again.capsules.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(again.capsules[i].center, cfg.capsules[i].center);
    EXPECT_EQ(again.capsules[i].orientation, cfg.capsules[i].orientation);
  }
}

TEST(Suspension, VolumeFractionSetsTheCount) {
  // 0.2 * 256 / (4 pi / 3) = 12.2 -> 12 cells.
  const Config cfg = build(load_string(
      "[domain]\nsize = [8.0, 4.0, 8.0]\n[grid]\ncells = [32, 32, 32]\n[suspension]\nvolume_fraction = 0.2\n"
      "[[capsule]]\nshape = \"biconcave\"\nlevel = 1\n",
      "case.toml"));
  EXPECT_EQ(cfg.capsules.size(), 12u);
  EXPECT_EQ(cfg.resolved.find("suspension", "volume_fraction"), nullptr);
}

TEST(Suspension, RefusesWhatItCannotDo) {
  EXPECT_NE(message(std::string(small) + "center = [0.0, 0.0, 0.0]\n").find("capsule[0].center: [suspension] generates"),
            std::string::npos);
  EXPECT_NE(message(std::string(small) + "[[capsule]]\n").find("exactly one [[capsule]]"), std::string::npos);
  // h_y = 4 / 16 = 0.25: the kernel reaches 0.5 a.
  EXPECT_NE(message("[domain]\nsize = [8.0, 4.0, 8.0]\n[grid]\ncells = [32, 16, 32]\n[suspension]\ncount = 2\n[[capsule]]\n")
                .find("must exceed the immersed-boundary kernel half-width"),
            std::string::npos);
  EXPECT_NE(message("[domain]\nsize = [6.0, 4.0, 6.0]\n[grid]\ncells = [24, 32, 24]\n[suspension]\nvolume_fraction = 0.6\n"
                    "[[capsule]]\nshape = \"biconcave\"\n")
                .find("lower suspension.count or suspension.volume_fraction"),
            std::string::npos);
  EXPECT_NE(message("[suspension]\ncount = 2\nvolume_fraction = 0.1\n[[capsule]]\n").find("not both"), std::string::npos);
}

TEST(Orientation, RotatedShapesAreCheckedAgainstTheWalls) {
  // A biconcave cell (rim radius 1.386) in a 3 a channel: flat (axis along y, the
  // default) it fits 0.2 a off the centre, edge-on (axis turned to z or x) it does not.
  const std::string box = "[domain]\nsize = [8.0, 3.0, 8.0]\n[[capsule]]\nshape = \"biconcave\"\n";
  EXPECT_EQ(message(box), "");
  EXPECT_EQ(message(box + "center = [0.0, 0.2, 0.0]\n"), "");
  const std::string off = "center = [0.0, 0.2, 0.0]\n";
  EXPECT_NE(message(box + off + "orientation = [1.0, 0.0, 0.0, 1.5707963267948966]\n").find("through a wall"), std::string::npos);
  EXPECT_NE(message(box + off + "inclination = 1.5707963267948966\n").find("through a wall"), std::string::npos);
  EXPECT_NE(message(box + "orientation = [0.0, 0.0, 0.0, 1.0]\n").find("must not be zero"), std::string::npos);
}

TEST(Suspension, TheExamplesValidateAndPack) {
  // Catches an example that no longer validates or no longer packs.
  for (const char* name : {"suspension_small.toml", "suspension_rbc30.toml"}) {
    const Config cfg = build(load_file(std::string(CAPSFLOW_SOURCE_DIR) + "/examples/" + name));
    EXPECT_EQ(cfg.capsules.size(), std::string(name) == "suspension_small.toml" ? 6u : 74u) << name;
  }
}
