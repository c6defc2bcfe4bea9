// Sweep and bifurcation files, and the motion object from a capsules.csv,
// in-process. Catches: bad campaign files accepted (unknown keys, bad
// values, missing base, invalid case configurations), a wrong grid or case
// names, and the motion summary reading columns by position or failing
// without the phase column.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "bifurcate.hpp"
#include "case_runner.hpp"
#include "capsflow/config/loader.hpp"
#include "capsflow/core/error.hpp"
#include "motion_summary.hpp"
#include "sweep.hpp"

namespace fs = std::filesystem;
using namespace capsflow::app;

namespace {

class Campaign : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("capsflow_campaign_" + std::to_string(getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
    write("base.toml", "[grid]\ncells = [16, 16, 16]\n[[capsule]]\nlevel = 1\n");
    write("pair.toml",
          "[grid]\ncells = [16, 16, 16]\n[[capsule]]\nlevel = 1\ncenter = [-2.5, 0.5, 0.0]\n"
          "[[capsule]]\nlevel = 1\ncenter = [2.5, -0.5, 0.0]\n");
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return dir / name;
  }
  // The ConfigError message of reading a sweep file, or "" when accepted.
  std::string sweep_error(const std::string& text) const {
    try {
      const auto s = read_sweep_file(write("s.toml", text));
      (void)sweep_cases(s);
      return "";
    } catch (const capsflow::ConfigError& e) {
      return e.what();
    }
  }
  std::string bif_error(const std::string& text) const {
    try {
      (void)read_bifurcation_file(write("b.toml", text));
      return "";
    } catch (const capsflow::ConfigError& e) {
      return e.what();
    }
  }
  fs::path dir;
};

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << "missing '" << (part) << "' in:\n" << (text)

}  // namespace

TEST_F(Campaign, SweepGridAndNames) {
  const auto s = read_sweep_file(write("s.toml", "base = \"base.toml\"\nout = \"R\"\njobs = 3\n[parameters]\n"
                                                  "\"capsule.0.viscosity_ratio\" = [0.5, 2]\ncapsule.0.G = [0.1, 0.2, 1.4]\n"));
  EXPECT_EQ(s.common.jobs, 3);
  EXPECT_EQ(s.common.base, dir / "base.toml");  // relative to the sweep file
  ASSERT_EQ(s.parameters.size(), 2u);           // a quoted and a nested key alike
  const auto cases = sweep_cases(s);
  ASSERT_EQ(cases.size(), 6u);
  EXPECT_EQ(cases[0].spec.name, "G_0.1__viscosity_ratio_0.5");
  EXPECT_EQ(cases[1].spec.name, "G_0.1__viscosity_ratio_2");
  EXPECT_EQ(cases[5].spec.name, "G_1.4__viscosity_ratio_2");
  EXPECT_EQ(cases[5].spec.overrides, (std::vector<std::string>{"capsule.0.G=1.4", "capsule.0.viscosity_ratio=2"}));
  EXPECT_EQ(cases[5].spec.run_dir, fs::path("R") / "G_1.4__viscosity_ratio_2");
  EXPECT_NE(cases[0].spec.fingerprint, cases[1].spec.fingerprint);
}

// Catches: two parameters ending alike (both capsules' G) giving clashing case names.
TEST_F(Campaign, SweepNamesOfKeysEndingAlike) {
  write("two.toml", "[grid]\ncells = [16, 16, 16]\n[[capsule]]\nlevel = 1\ncenter = [-2.5, 0.0, 0.0]\n"
                    "[[capsule]]\nlevel = 1\ncenter = [2.5, 0.0, 0.0]\n");
  const auto s = read_sweep_file(write("s.toml", "base = \"two.toml\"\n[parameters]\n\"capsule.0.G\" = [0.1]\n"
                                                  "\"capsule.1.G\" = [0.2]\n\"flow.Re\" = [0.01]\n"));
  const auto cases = sweep_cases(s);
  ASSERT_EQ(cases.size(), 1u);
  EXPECT_EQ(cases[0].spec.name, "capsule-0-G_0.1__capsule-1-G_0.2__Re_0.01");
}

TEST_F(Campaign, BadSweepFilesAreRefused) {
  EXPECT_HAS(sweep_error("base = \"base.toml\"\njbos = 2\n[parameters]\n\"capsule.0.G\" = [0.1]\n"),
             "jbos: unknown key; did you mean 'jobs'?");
  EXPECT_HAS(sweep_error("[parameters]\n\"capsule.0.G\" = [0.1]\n"), "base: missing");
  EXPECT_HAS(sweep_error("base = \"nope.toml\"\n[parameters]\n\"capsule.0.G\" = [0.1]\n"), "no such file");
  EXPECT_HAS(sweep_error("base = \"base.toml\"\njobs = 0\n[parameters]\n\"capsule.0.G\" = [0.1]\n"),
             "jobs: must be an integer from 1 to 4096");
  EXPECT_HAS(sweep_error("base = \"base.toml\"\n"), "parameters: missing");
  EXPECT_HAS(sweep_error("base = \"base.toml\"\n[parameters]\n\"capsule.0.G\" = 0.1\n"), "must be a non-empty list");
  EXPECT_HAS(sweep_error("base = \"base.toml\"\n[parameters]\n\"capsule.0.G\" = [0.1, 0.1]\n"), "listed twice");
  // A key or value the configuration refuses: the loader's message, naming the case.
  EXPECT_HAS(sweep_error("base = \"base.toml\"\n[parameters]\n\"capsule.0.viscosity_rato\" = [1.0]\n"),
             "did you mean 'viscosity_ratio'?");
  EXPECT_HAS(sweep_error("base = \"base.toml\"\n[parameters]\n\"capsule.0.G\" = [0.1, -1.0]\n"), "case G_-1");
  EXPECT_HAS(sweep_error("base = \"base.toml\"\nset = [\"time.t_end\"]\n[parameters]\n\"capsule.0.G\" = [0.1]\n"),
             "set: must be a list of \"key.path=value\" strings");
  EXPECT_HAS(sweep_error("base = \"base.toml\"\n[parameters\n"), "not valid TOML");
  // Every problem at once.
  EXPECT_HAS(sweep_error("base = 3\njobs = -1\n[parameters]\n\"capsule.0.G\" = []\n"), "3 problems");
}

TEST_F(Campaign, BifurcationCasesSetHeightAndOffsets) {
  const auto b = read_bifurcation_file(
      write("b.toml", "base = \"pair.toml\"\ny_low = 0.1\ny_high = 1.0\ntolerance = 0.05\nheights = [10, 20]\n"));
  EXPECT_EQ(b.heights, (std::vector<double>{10, 20}));
  EXPECT_DOUBLE_EQ(b.center_a[0], -2.5);
  const auto c = bifurcation_case(b, 20.0, 0.3);
  EXPECT_EQ(c.overrides, (std::vector<std::string>{"domain.size=[10.0,20.0,10.0]", "grid.cells=[16,32,16]",
                                                   "capsule[0].center=[-2.5,0.3,0.0]", "capsule[1].center=[2.5,-0.3,0.0]"}));
  EXPECT_EQ(c.name, "Ly_20__y0_0.3");
  // With t_end_factor: t_end = max(base 10, 2 * 5 / (2 y0)).
  const auto f = read_bifurcation_file(
      write("f.toml", "base = \"pair.toml\"\ny_low = 0.1\ny_high = 1.0\ntolerance = 0.05\nt_end_factor = 2\n"));
  EXPECT_EQ(bifurcation_case(f, 10.0, 0.1).overrides.back(), "time.t_end=50.0");
  EXPECT_EQ(bifurcation_case(f, 10.0, 1.0).overrides.back(), "time.t_end=10.0");
}

// `G = [...]`: one bisection per G and height, both capsules' G set, each G in
// its own folder (the paper's Fig. 14 has a curve per G). Catches: a G applied
// to one capsule only, two G values sharing run directories, or a list whose
// cases are not validated.
TEST_F(Campaign, BifurcationCasesPerG) {
  const auto b = read_bifurcation_file(write(
      "g.toml", "base = \"pair.toml\"\ny_low = 0.1\ny_high = 1.0\ntolerance = 0.05\nG = [0.1, 0.5]\n"
                "reversing_outcomes = [\"reversing\", \"rotation\"]\n"));
  EXPECT_EQ(b.G_values, (std::vector<double>{0.1, 0.5}));
  EXPECT_EQ(b.reversing_outcomes, (std::vector<std::string>{"reversing", "rotation"}));
  EXPECT_EQ(b.crossing_outcomes, (std::vector<std::string>{"crossing"}));
  const auto c = bifurcation_case(b, 10.0, 0.3, 0.5);
  EXPECT_EQ(c.overrides, (std::vector<std::string>{"domain.size=[10.0,10.0,10.0]", "grid.cells=[16,16,16]",
                                                   "capsule[0].center=[-2.5,0.3,0.0]", "capsule[1].center=[2.5,-0.3,0.0]",
                                                   "capsule[0].G=0.5", "capsule[1].G=0.5"}));
  EXPECT_EQ(c.name, "G_0.5__Ly_10__y0_0.3");
  EXPECT_EQ(c.run_dir.filename(), "y0_0.3");
  EXPECT_EQ(c.run_dir.parent_path().parent_path().filename(), "G_0.5");
  EXPECT_NE(c.fingerprint, bifurcation_case(b, 10.0, 0.3, 0.1).fingerprint);
  // Without a G list: the base's G and the folders as before.
  EXPECT_EQ(bifurcation_case(b, 10.0, 0.3).name, "Ly_10__y0_0.3");
}

TEST_F(Campaign, BadBifurcationFilesAreRefused) {
  const std::string ok = "base = \"pair.toml\"\ny_low = 0.1\ny_high = 1.0\ntolerance = 0.05\n";
  EXPECT_HAS(bif_error(ok + "G = [0.1, 0.1]\n"), "G: 0.1 listed twice");
  EXPECT_HAS(bif_error(ok + "G = 0.1\n"), "G: must be a non-empty list");
  EXPECT_HAS(bif_error(ok + "G = [0.1, -0.2]\n"), "G: every value must be a positive number");
  EXPECT_HAS(bif_error(ok + "heights = [5, 5]\n"), "heights: 5 listed twice");
  EXPECT_HAS(bif_error(ok + "reversing_outcomes = [\"revresing\"]\n"),
             "reversing_outcomes: revresing is not a pair outcome; allowed: crossing, reversing, rotation, collision");
  EXPECT_HAS(bif_error(ok + "crossing_outcomes = []\n"), "crossing_outcomes: must be a non-empty list");
  EXPECT_HAS(bif_error(ok + "crossing_outcomes = [\"crossing\", \"reversing\"]\n"),
             "reversing is in both reversing_outcomes and crossing_outcomes");
  EXPECT_HAS(bif_error("base = \"pair.toml\"\ny_low = 0.1\ny_hihg = 1.0\ntolerance = 0.05\n"),
             "y_hihg: unknown key; did you mean 'y_high'?");
  EXPECT_HAS(bif_error("base = \"pair.toml\"\ny_low = 1.0\ny_high = 0.5\ntolerance = 0.05\n"), "must be below y_high");
  EXPECT_HAS(bif_error("base = \"pair.toml\"\ny_low = 0.1\ny_high = 1.0\ntolerance = -1\n"),
             "tolerance: must be a positive number");
  EXPECT_HAS(bif_error("base = \"pair.toml\"\ny_low = 0.1\ny_high = 1.0\ntolerance = 0.1\nheights = [10, \"x\"]\n"),
             "heights: every value must be a positive number (channel heights Ly (in a))");
  EXPECT_HAS(bif_error("base = \"base.toml\"\ny_low = 0.1\ny_high = 1.0\ntolerance = 0.1\n"), "a pair needs exactly 2");
  // y_high puts the capsules through the walls of a low channel: the configuration's own check.
  EXPECT_HAS(bif_error("base = \"pair.toml\"\ny_low = 0.1\ny_high = 4.5\ntolerance = 0.1\n"), "Ly = 10, y0 = 4.5");
}

TEST_F(Campaign, MotionFromCapsulesCsvByColumnName) {
  // Two capsules interleaved, columns in an unusual order, no phase column.
  std::string csv = "theta,capsule,D,t\n";
  for (int i = 0; i <= 1000; ++i) {
    const double t = 0.05 * i;
    csv += std::to_string(0.4 + 0.1 * std::sin(2 * std::numbers::pi * t / 5.0)) + ",0,0.1," + std::to_string(t) + "\n";
    csv += std::to_string(0.3) + ",1,0.1," + std::to_string(t) + "\n";
  }
  const auto table = capsflow::io::CsvTable::parse(csv, "capsules.csv");
  const auto m0 = capsule_motion(table, 0);
  EXPECT_EQ(m0.regime, capsflow::analysis::MotionRegime::swinging) << m0.reason;
  EXPECT_NEAR(m0.period, 5.0, 0.05);
  EXPECT_TRUE(std::isnan(m0.tank_treading_frequency));
  EXPECT_EQ(capsule_motion(table, 1).regime, capsflow::analysis::MotionRegime::steady);
  // Without theta: undetermined, saying why.
  const auto none = capsule_motion(capsflow::io::CsvTable::parse("t,capsule\n0,0\n", "c.csv"), 0);
  EXPECT_EQ(none.regime, capsflow::analysis::MotionRegime::undetermined);
  EXPECT_HAS(none.reason, "no column 'theta'");
  // The JSON object has the contract's fields, null where unknown.
  const auto j = motion_json(m0).dump(-1);
  EXPECT_HAS(j, "\"regime\":\"swinging\"");
  EXPECT_HAS(j, "\"tank_treading_frequency\":null");
  for (const char* f : {"mean_theta", "swing_amplitude", "period"}) EXPECT_HAS(j, std::string("\"") + f + "\":");
}

TEST(CsvCell, QuotesOnlyWhenNeeded) {
  EXPECT_EQ(csv_cell("abc"), "abc");
  EXPECT_EQ(csv_cell("[1,2]"), "\"[1,2]\"");
  EXPECT_EQ(csv_cell("say \"x\""), "\"say \"\"x\"\"\"");
}

// The example campaign files are valid; their bases are written elsewhere
// (examples/rbc_swinging.toml, examples/pair_spheres.toml), so a missing
// base skips. Catches: an example that no longer parses or names a key
// the configuration refuses.
TEST(CampaignExamples, AreValid) {
  const fs::path examples = fs::path(CAPSFLOW_SOURCE_DIR) / "examples";
  int checked = 0;
  if (fs::exists(examples / "rbc_swinging.toml")) {
    const auto s = read_sweep_file(examples / "rbc_phase_diagram.toml");
    EXPECT_EQ(sweep_cases(s).size(), 25u);
    const auto dense = read_sweep_file(examples / "rbc_phase_diagram_dense.toml");  // issue #20's grid
    EXPECT_EQ(sweep_cases(dense).size(), 48u);
    ++checked;
  }
  if (fs::exists(examples / "pair_spheres.toml")) {
    const auto b = read_bifurcation_file(examples / "pair_bifurcation.toml");
    EXPECT_EQ(b.heights, (std::vector<double>{5.0, 10.0}));
    const auto fig14 = read_bifurcation_file(examples / "pair_bifurcation_fig14.toml");
    EXPECT_EQ(fig14.G_values, (std::vector<double>{0.1, 0.2, 0.5}));
    const auto fig17 = read_bifurcation_file(examples / "pair_bifurcation_rbc.toml");  // biconcave cells: orbits above y0c
    EXPECT_EQ(fig17.crossing_outcomes, (std::vector<std::string>{"crossing", "rotation"}));
    const auto fine = read_bifurcation_file(examples / "pair_bifurcation_rbc_fine.toml");  // the same at h = a/6
    EXPECT_EQ(fine.G_values, fig17.G_values);
    EXPECT_EQ(fine.crossing_outcomes, fig17.crossing_outcomes);
    ++checked;
  }
  if (checked == 0) GTEST_SKIP() << "the examples' base configurations are not in this tree yet";
}

// A case finished by a capsflow that did not know a key yet (its config.toml lists every key it
// knew, its summary the fingerprint over them) is still finished now, with the new key at its
// default; a case whose values differ is not. Catches a campaign that runs every finished case
// again after an upgrade adds a key, and a check that accepts a run of another configuration.
TEST(CaseIsFinished, AcrossAnAddedKeyButNotAcrossAnotherValue) {
  const fs::path dir = fs::temp_directory_path() / ("capsflow_case_finished_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path base = CAPSFLOW_SOURCE_DIR "/examples/single_sphere.toml";
  const std::vector<std::string> overrides{"time.t_end=1.0"};
  const std::string wanted = case_fingerprint(base, overrides);
  // The run as an older capsflow wrote it: every key but ib.velocity_correction.
  std::string toml = capsflow::config::load_file(base, overrides).to_toml();
  const std::size_t at = toml.find("velocity_correction = ");
  ASSERT_NE(at, std::string::npos);
  toml.erase(at, toml.find('\n', at) - at + 1);
  auto write_run = [&](const std::string& text) {
    std::ofstream(dir / "config.toml") << text;
    const std::string old_fp = capsflow::config::load_file(dir / "config.toml").fingerprint_of_given();
    std::ofstream(dir / "summary.json") << "{\"status\": \"finished\", \"config_fingerprint\": \"" << old_fp << "\"}\n";
    return old_fp;
  };
  EXPECT_NE(write_run(toml), wanted);  // the stored fingerprint is the old one
  EXPECT_TRUE(case_is_finished(dir, wanted));
  // The same older run with another G is not this case.
  std::string other = toml;
  const std::size_t g = other.find("\nG = ");
  ASSERT_NE(g, std::string::npos);
  other.replace(g, other.find('\n', g + 1) - g, "\nG = 0.2");
  write_run(other);
  EXPECT_FALSE(case_is_finished(dir, wanted));
  // A summary whose fingerprint is not its config.toml's (edited by hand) is not trusted.
  std::ofstream(dir / "config.toml") << toml;
  std::ofstream(dir / "summary.json") << "{\"status\": \"finished\", \"config_fingerprint\": \"0123456789abcdef\"}\n";
  EXPECT_FALSE(case_is_finished(dir, wanted));
  fs::remove_all(dir);
}
