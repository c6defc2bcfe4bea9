// summary.json's `pair` object from a run directory (apps/capsflow/pair_summary.hpp).
// Catches: columns read by position instead of by name, rows of the two capsules
// paired wrongly, contacts.csv ignored for the min gap, a `pair` object written for
// runs that do not have exactly two capsules.
#include "pair_summary.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "capsflow/config/loader.hpp"

using namespace capsflow;
namespace fs = std::filesystem;

namespace {

// A crossing pair: capsule 0 from (-5, 0.5) to (+5, 0.6), capsule 1 mirrored, 41 rows each;
// columns in an unusual order with extras, as a later capsules.csv may have.
fs::path synthetic_run(bool with_contacts) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("capsflow_pair_summary_{}", with_contacts ? 1 : 0);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream caps(dir / "capsules.csv");
  caps << "t,capsule,D,cz,cy,cx,volume,phase\n";
  std::ofstream con;
  if (with_contacts) {
    con.open(dir / "contacts.csv");
    con << "t,capsule_a,capsule_b,gap\n";
  }
  for (int i = 0; i <= 40; ++i) {
    const double t = 0.5 * i, x = -5 + 0.25 * i, y = 0.5 + 0.1 * i / 40.0;
    caps << fmt::format("{},0,0.1,0,{},{},4.18879,0\n", t, y, x);
    caps << fmt::format("{},1,0.1,0,{},{},4.18879,0\n", t, -y, -x);
    if (with_contacts && std::abs(x) < 1.0) con << fmt::format("{},0,1,{}\n", t, 0.1 + std::abs(x));
  }
  return dir;
}

}  // namespace

TEST(PairSummary, ReadsColumnsByNameAndClassifies) {
  const auto dir = synthetic_run(false);
  bool from_contacts = true;
  const auto p = app::analyse_pair_run(dir, 20.0, 10.0, &from_contacts);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->outcome, analysis::PairOutcome::crossing) << p->reason;
  EXPECT_NEAR(p->initial_offset, 1.0, 1e-12);
  EXPECT_NEAR(p->final_offset, 1.2, 1e-12);
  EXPECT_NEAR(p->shift, 0.2, 1e-12);
  EXPECT_FALSE(from_contacts);
  // Centroid estimate: at x = 0 the distance is 2 y = 1.1, minus two radii (volume 4 pi / 3: R = 1).
  EXPECT_NEAR(p->min_gap, 1.1 - 2.0, 1e-4);
}

TEST(PairSummary, MinGapFromContactsCsv) {
  const auto dir = synthetic_run(true);
  bool from_contacts = false;
  const auto p = app::analyse_pair_run(dir, 20.0, 10.0, &from_contacts);
  ASSERT_TRUE(p.has_value());
  EXPECT_TRUE(from_contacts);
  // Measured rows (|x| < 1) take precedence there: 0.1 at x = 0, where the centroid estimate says -0.9.
  EXPECT_NEAR(p->min_gap, 0.1, 1e-12);
}

TEST(PairSummary, OnlyForTwoCapsules) {
  const auto dir = synthetic_run(true);
  const auto one = config::build(config::builtin_default({}));
  io::JsonObject j;
  app::add_pair_summary(dir, one, j);
  EXPECT_EQ(j.dump().find("pair"), std::string::npos);
  const auto pair = config::build(config::builtin_default(
      {"domain.size=[20.0, 10.0, 10.0]", "capsule[0].center=[-5.0, 0.5, 0.0]", "capsule[1].center=[5.0, -0.5, 0.0]"}));
  ASSERT_EQ(pair.capsules.size(), 2u);
  app::add_pair_summary(dir, pair, j);
  EXPECT_NE(j.dump().find("\"pair\""), std::string::npos) << j.dump();
  EXPECT_NE(j.dump().find("\"crossing\""), std::string::npos) << j.dump();
}
