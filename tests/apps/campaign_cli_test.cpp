// `capsflow sweep` and `capsflow bifurcate` through the real binary, on
// tiny cases (16^3 grid, level-1 capsules, 3 steps). Catches: cases not run
// as children, a sweep.csv with missing or wrong rows, a second invocation
// that reruns finished cases, a failed case that stops the others or is not
// reported, bad files that exit 0, and a bifurcation that does not write
// its table.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "shell.hpp"

namespace fs = std::filesystem;

namespace {

using capsflow_tests::Result;

Result capsflow(const std::string& args, const fs::path& cwd) {
  return capsflow_tests::shell("cd '" + cwd.string() + "' && " + std::string(CAPSFLOW_EXE) + " " + args);
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

constexpr const char* tiny_base =
    "[domain]\nsize = [10.0, 10.0, 10.0]\n[grid]\ncells = [16, 16, 16]\n[time]\nt_end = 0.03\ndt = 0.01\n"
    "[output]\nevery = 1\nmembranes_every = 0\n[checkpoint]\nminutes = 0.0\n";

class CampaignCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("capsflow_campaign_cli_" + std::to_string(getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(dir / name) << text; }
  fs::path dir;
};

#define EXPECT_OUTPUT_HAS(result, text) \
  EXPECT_NE((result).output.find(text), std::string::npos) << "missing '" << (text) << "' in:\n" << (result).output

}  // namespace

TEST_F(CampaignCli, SweepRunsWritesTableAndResumes) {
  write("base.toml", std::string(tiny_base) + "[[capsule]]\nlevel = 1\nG = 0.1\n");
  write("sweep.toml", "base = \"base.toml\"\nout = \"root\"\njobs = 2\nthreads = 1\n[parameters]\n"
                      "\"capsule.0.viscosity_ratio\" = [1.0, 2.0]\n\"capsule.0.G\" = [0.1, 0.2]\n");
  // A file where one case's run directory would go: that case fails, the others run.
  fs::create_directories(dir / "root");
  std::ofstream(dir / "root" / "G_0.2__viscosity_ratio_2") << "not a run directory\n";
  auto r = capsflow("sweep sweep.toml", dir);
  EXPECT_NE(r.code, 0) << r.output;
  EXPECT_OUTPUT_HAS(r, "G_0.2__viscosity_ratio_2: failed");
  auto rows = lines(read(dir / "root" / "sweep.csv"));
  ASSERT_EQ(rows.size(), 5u) << read(dir / "root" / "sweep.csv");
  EXPECT_EQ(rows[0].rfind("case,capsule.0.G,capsule.0.viscosity_ratio,status,wall_seconds,regime,mean_theta,"
                          "swing_amplitude,period,tank_treading_frequency,sequence,changed_at,D,theta,run_dir", 0), 0u) << rows[0];
  EXPECT_EQ(rows[1].rfind("G_0.1__viscosity_ratio_1,0.1,1,finished,", 0), 0u) << rows[1];
  EXPECT_EQ(rows[2].rfind("G_0.1__viscosity_ratio_2,0.1,2,finished,", 0), 0u) << rows[2];
  EXPECT_EQ(rows[3].rfind("G_0.2__viscosity_ratio_1,0.2,1,finished,", 0), 0u) << rows[3];
  EXPECT_EQ(rows[4].rfind("G_0.2__viscosity_ratio_2,0.2,2,failed,", 0), 0u) << rows[4];
  EXPECT_NE(rows[1].find(",undetermined,"), std::string::npos) << rows[1];  // 3 rows are too few to classify
  const auto summary = read(dir / "root" / "G_0.1__viscosity_ratio_1" / "summary.json");
  EXPECT_NE(summary.find("\"motion\":{\"regime\":\"undetermined\""), std::string::npos) << summary;

  // Second invocation, the obstacle removed: only the failed case runs.
  fs::remove(dir / "root" / "G_0.2__viscosity_ratio_2");
  const auto stamp = fs::last_write_time(dir / "root" / "G_0.1__viscosity_ratio_1" / "summary.json");
  r = capsflow("sweep sweep.toml", dir);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_OUTPUT_HAS(r, "3 already finished");
  EXPECT_OUTPUT_HAS(r, "G_0.1__viscosity_ratio_1: reused");
  EXPECT_OUTPUT_HAS(r, "G_0.2__viscosity_ratio_2: finished");
  EXPECT_EQ(fs::last_write_time(dir / "root" / "G_0.1__viscosity_ratio_1" / "summary.json"), stamp);
  rows = lines(read(dir / "root" / "sweep.csv"));
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[4].rfind("G_0.2__viscosity_ratio_2,0.2,2,finished,", 0), 0u) << rows[4];

  // Third: nothing to run at all.
  r = capsflow("sweep sweep.toml", dir);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_OUTPUT_HAS(r, "4 already finished");
  EXPECT_EQ(r.output.find(": finished"), std::string::npos) << r.output;
}

TEST_F(CampaignCli, BadFilesAreRefused) {
  write("base.toml", std::string(tiny_base) + "[[capsule]]\nlevel = 1\n");
  write("bad_sweep.toml", "base = \"base.toml\"\njobz = 2\n[parameters]\n\"capsule.0.G\" = [0.1]\n");
  auto r = capsflow("sweep bad_sweep.toml", dir);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_OUTPUT_HAS(r, "did you mean 'jobs'?");
  EXPECT_FALSE(fs::exists(dir / "runs"));
  write("bad_bif.toml", "base = \"base.toml\"\ny_low = 0.1\ny_high = 1.0\ntolerance = 0.1\n");
  r = capsflow("bifurcate bad_bif.toml", dir);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_OUTPUT_HAS(r, "a pair needs exactly 2");
  r = capsflow("sweep missing.toml", dir);
  EXPECT_EQ(r.code, 3) << r.output;
  r = capsflow("sweep --help", dir);
  EXPECT_EQ(r.code, 0);
  EXPECT_OUTPUT_HAS(r, "--jobs");
}

// Without the pair analysis' verdict (or with `undetermined`) the bisection
// stops at its first end and says so; the table is written either way.
TEST_F(CampaignCli, BifurcateWritesItsTables) {
  write("pair.toml", std::string(tiny_base) + "[[capsule]]\nlevel = 1\ncenter = [-2.5, 0.5, 0.0]\n"
                                              "[[capsule]]\nlevel = 1\ncenter = [2.5, -0.5, 0.0]\n");
  write("bif.toml", "base = \"pair.toml\"\nout = \"bif\"\njobs = 2\nthreads = 1\ny_low = 0.2\ny_high = 1.0\n"
                    "tolerance = 0.1\n");
  const auto r = capsflow("bifurcate bif.toml", dir);
  const auto table = read(dir / "bif" / "bifurcation.csv");
  const auto rows = lines(table);
  ASSERT_EQ(rows.size(), 2u) << r.output << table;
  EXPECT_EQ(rows[0], "Ly,G,y0c,low,high,evaluations,converged,message");
  EXPECT_EQ(rows[1].rfind("10,0.1,", 0), 0u) << rows[1];
  const auto evals = lines(read(dir / "bif" / "evaluations.csv"));
  EXPECT_GE(evals.size(), 2u);
  EXPECT_TRUE(fs::exists(dir / "bif" / "Ly_10" / "y0_0.2" / "summary.json"));
  if (rows[1].find(",true,") == std::string::npos) {
    EXPECT_EQ(r.code, 6) << r.output;
  }
}
