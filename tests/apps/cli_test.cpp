// The command line as a user meets it: the real binary, its exit codes and
// messages. Catches: bad input that exits 0, aborts or stack traces instead
// of messages, a run directory missing its files, and overwritten runs; and
// inputs that must be refused up front (issue 19): each refusal's exit code
// and a message that names the key and what to change.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "shell.hpp"

namespace fs = std::filesystem;

namespace {

using capsflow_tests::Result;

Result capsflow_command(const std::string& cmd) { return capsflow_tests::shell(cmd); }

Result capsflow(const std::string& args) { return capsflow_command(std::string(CAPSFLOW_EXE) + " " + args); }

// The same with the OpenMP wait variables removed from the environment and `env` ("NAME=VALUE ...") added.
Result capsflow_in(const std::string& env, const std::string& args) {
  return capsflow_command("env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT " + env + " " + CAPSFLOW_EXE + " " + args);
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("capsflow_cli_" + std::to_string(getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
  static std::string read(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  fs::path dir;
};

// TOML text without comments and blank lines: the values a config sets.
std::string values_only(const std::string& toml) {
  std::istringstream in(toml);
  std::string out;
  for (std::string line; std::getline(in, line);) {
    line = line.substr(0, line.find('#'));
    while (!line.empty() && line.back() == ' ') line.pop_back();
    if (!line.empty()) out += line + "\n";
  }
  return out;
}

#define EXPECT_OUTPUT_HAS(result, text) \
  EXPECT_NE((result).output.find(text), std::string::npos) << "missing '" << (text) << "' in:\n" << (result).output

}  // namespace

TEST_F(Cli, VersionHelpInfo) {
  auto v = capsflow("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_OUTPUT_HAS(v, "capsflow 0.");
  auto h = capsflow("--help");
  EXPECT_EQ(h.code, 0);
  for (const char* sub : {"run", "resume", "info", "config"}) EXPECT_OUTPUT_HAS(h, sub);
  auto i = capsflow("info");
  EXPECT_EQ(i.code, 0);
  for (const char* lib : {"git", "fftw-3", "hdf5", "openmp", "threads", "mpi "}) EXPECT_OUTPUT_HAS(i, lib);
  EXPECT_NE(capsflow("").code, 0) << "no subcommand must not succeed silently";
}

// Spinning OpenMP threads halve the speed beside a busy core (apps/capsflow/wait_policy.hpp):
// capsflow waits passively unless the user chose a policy, and its log says which.
TEST_F(Cli, ThreadsWaitPassivelyUnlessTheUserChoseAPolicy) {
  auto i = capsflow_in("", "info");
  EXPECT_EQ(i.code, 0);
  EXPECT_OUTPUT_HAS(i, "openmp waiting  passive (OMP_WAIT_POLICY set by capsflow");
  auto a = capsflow_in("OMP_WAIT_POLICY=active", "info");
  EXPECT_OUTPUT_HAS(a, "openmp waiting  OMP_WAIT_POLICY=active (from the environment)");
  auto s = capsflow_in("GOMP_SPINCOUNT=1000", "info");
  EXPECT_OUTPUT_HAS(s, "openmp waiting  GOMP_SPINCOUNT=1000 (from the environment)");
  auto r = capsflow_in("", "run --dry-run --threads 2 --out " + (dir / "r").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(read(dir / "r" / "log.txt").find("2 OpenMP threads, waiting passive (OMP_WAIT_POLICY set by capsflow"),
            std::string::npos)
      << read(dir / "r" / "log.txt");
}

TEST_F(Cli, TypoedKeyFails) {
  auto r = capsflow("run --dry-run " + write("typo.toml", "[grid]\ncels = [64, 64, 64]\n") + " --out " + (dir / "r").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_OUTPUT_HAS(r, "typo.toml:2:1: grid.cels: unknown key; did you mean 'cells'?");
  EXPECT_FALSE(fs::exists(dir / "r")) << "a failed validation must not leave a run directory";
}

TEST_F(Cli, WrongTypeFails) {
  auto r = capsflow("run --dry-run " + write("type.toml", "[flow]\nRe = \"low\"\n"));
  EXPECT_EQ(r.code, 2);
  EXPECT_OUTPUT_HAS(r, "type.toml:2:6: flow.Re: must be a number (got the string \"low\")");
}

TEST_F(Cli, OutOfRangeFails) {
  auto r = capsflow("run --dry-run " + write("range.toml", "[[capsule]]\nG = -0.1\n"));
  EXPECT_EQ(r.code, 2);
  EXPECT_OUTPUT_HAS(r, "range.toml:2:5: capsule[0].G = -0.1: must be > 0");
}

TEST_F(Cli, MissingFileFails) {
  auto r = capsflow("run --dry-run " + (dir / "nope.toml").string());
  EXPECT_EQ(r.code, 3);
  EXPECT_OUTPUT_HAS(r, "cannot read configuration file");
  EXPECT_OUTPUT_HAS(r, "nope.toml");
}

TEST_F(Cli, BadOverrideFails) {
  auto r = capsflow("run --dry-run --set capsule[0].level=12");
  EXPECT_EQ(r.code, 2);
  EXPECT_OUTPUT_HAS(r, "--set capsule[0].level=12: capsule[0].level = 12: must be 0 <= x <= 7");
  EXPECT_NE(capsflow("run --dry-run --threads 0").code, 0);
}

TEST_F(Cli, DryRunOfTheDefaultCaseMakesACompleteRunDirectory) {
  const fs::path out = dir / "demo";
  auto r = capsflow("run --dry-run --out " + out.string() + " --threads 1");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_OUTPUT_HAS(r, "5120 elements");
  for (const char* f : {"config.toml", "log.txt", "plan.txt", "summary.json"}) EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_NE(read(out / "summary.json").find("\"status\": \"planned\""), std::string::npos);
  EXPECT_NE(read(out / "log.txt").find("1 OpenMP threads"), std::string::npos);
  // The written config is a complete, valid configuration of the same case.
  auto again = capsflow("config show " + (out / "config.toml").string());
  EXPECT_EQ(again.code, 0) << again.output;
  auto builtin = capsflow("config show");
  EXPECT_EQ(values_only(again.output), values_only(builtin.output));

  auto twice = capsflow("run --dry-run --out " + out.string());
  EXPECT_EQ(twice.code, 3);
  EXPECT_OUTPUT_HAS(twice, "already exists");
  EXPECT_EQ(capsflow("run --dry-run --force --set flow.Re=0.01 --out " + out.string()).code, 0);
  EXPECT_NE(read(out / "config.toml").find("Re = 0.01"), std::string::npos);
}

TEST_F(Cli, CapsuleRunWritesTimeSeriesAndSummary) {
  const fs::path out = dir / "caps";
  auto r = capsflow("run --out " + out.string() +
                    " --set grid.cells=[32,32,32] --set domain.size=[8.0,8.0,8.0] --set capsule[0].level=3 --set time.t_end=0.25"
                    " --set output.every=4");
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string csv = read(out / "capsules.csv");
  EXPECT_EQ(csv.rfind("t,capsule,cx,cy,cz,D,theta,volume,area", 0), 0u) << csv.substr(0, 80);
  EXPECT_NE(read(out / "fluid.csv").find("t,kinetic_energy"), std::string::npos);
  const std::string summary = read(out / "summary.json");
  for (const char* key : {"\"status\": \"finished\"", "\"steps\": 16", "\"capsules\": [{\"D\":", "\"volume_change\":"})
    EXPECT_NE(summary.find(key), std::string::npos) << key << " in " << summary;
}

TEST_F(Cli, FailedRunsLeaveASummary) {
  const fs::path out = dir / "bad";
  auto r = capsflow("run --out " + out.string() + " --set grid.cells=[32,32,32] --set domain.size=[8.0,8.0,8.0]"
                    " --set capsule[0].level=3 --set time.dt=0.3 --set time.t_end=3.0 --set time.on_instability=stop");
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_OUTPUT_HAS(r, "unstable");
  EXPECT_NE(read(out / "summary.json").find("\"status\": \"failed\""), std::string::npos);
}

TEST_F(Cli, ViscosityRatioRunsAndLogsKrylovIterations) {
  const fs::path out = dir / "lam";
  auto lam = capsflow("run --out " + out.string() + " --set capsule[0].viscosity_ratio=2.0 --set grid.cells=[32,32,32]"
                      " --set domain.size=[8.0,8.0,8.0] --set capsule[0].level=3 --set time.t_end=0.1");
  EXPECT_EQ(lam.code, 0) << lam.output;
  EXPECT_NE(read(out / "log.txt").find("GMRES iterations per step max"), std::string::npos);
}

TEST_F(Cli, ResumeFailsClearly) {
  auto none = capsflow("resume " + (dir / "missing").string());
  EXPECT_EQ(none.code, 3);
  EXPECT_OUTPUT_HAS(none, "does not exist");
  ASSERT_EQ(capsflow("run --dry-run --out " + (dir / "r").string()).code, 0);
  auto r = capsflow("resume " + (dir / "r").string());
  EXPECT_EQ(r.code, 3);
  EXPECT_OUTPUT_HAS(r, "no checkpoint");
}

TEST_F(Cli, ConfigExplain) {
  auto t = capsflow("config explain");
  EXPECT_EQ(t.code, 0);
  EXPECT_OUTPUT_HAS(t, "viscosity_ratio = 1.0");
  auto m = capsflow("config explain --format markdown");
  EXPECT_EQ(m.code, 0);
  EXPECT_OUTPUT_HAS(m, "| `cells` |");
  EXPECT_NE(capsflow("config explain --format html").code, 0);
}

TEST_F(Cli, SurfaceCommand) {
  auto r = capsflow("surface --shape biconcave --level 3 --json");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_OUTPUT_HAS(r, "\"elements\": 1280");
  EXPECT_OUTPUT_HAS(r, "\"reduced_volume\": 0.6");
  auto t = capsflow("surface --base octahedron --level 2 --scheme paper");
  EXPECT_EQ(t.code, 0);
  EXPECT_OUTPUT_HAS(t, "128 elements");
  EXPECT_NE(capsflow("surface --scheme butterfly").code, 0);
  auto bad = capsflow("surface --mesh " + write("hole.off", "OFF\n4 3 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n"));
  EXPECT_EQ(bad.code, 3);
  EXPECT_OUTPUT_HAS(bad, "hole");
}

TEST_F(Cli, MaterialTester) {
  auto u = capsflow("material --law skalak --C 10 --test uniaxial --stretch 1.5 --json");
  ASSERT_EQ(u.code, 0) << u.output;
  EXPECT_OUTPUT_HAS(u, "\"T1\": 3.0241");  // validation notes 1: 3.024101
  EXPECT_OUTPUT_HAS(u, "\"lambda2\": 0.6746");
  auto p = capsflow("material --test inflation --stretch 1.1 --level 3 --json");
  ASSERT_EQ(p.code, 0) << p.output;
  EXPECT_OUTPUT_HAS(p, "\"pressure\": 0.79");   // Laplace 0.791866; 1280 elements give 0.7965 (a_h < a)
  EXPECT_OUTPUT_HAS(p, "\"laplace_pressure\": 0.79186");
  // Flat patches: the shell's mid-surface is the neo-Hookean membrane.
  auto shell = capsflow("material --law shell --thickness 0.05 --test equibiaxial --stretch 1.1 --json");
  EXPECT_EQ(shell.code, 0) << shell.output;
  EXPECT_OUTPUT_HAS(shell, "\"T1\": 0.43552");  // validation notes 1: NH 0.435526
  EXPECT_NE(capsflow("material --stretch -1").code, 0);
}

TEST_F(Cli, PureFluidRunWritesFluidCsv) {
  // Stokes Poiseuille-Couette flow: walls at +-1 moving at +-1 and a unit body force along x;
  // the wall shear stresses are 1 - 1 = 0 (top) and 1 + 1 = 2 (bottom), exact on the grid.
  const std::string cfg = write("pois.toml",
                                "[domain]\nsize = [4.0, 2.0, 4.0]\n[grid]\ncells = [8, 16, 8]\n"
                                "[flow]\nbody_force = [1.0, 0.0, 0.0]\n[time]\nt_end = 1.0\n");
  auto r = capsflow("run " + cfg + " --out " + (dir / "pois").string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::istringstream csv(read(dir / "pois" / "fluid.csv"));
  std::string header, row, last;
  std::getline(csv, header);
  EXPECT_EQ(header, "t,kinetic_energy,wall_shear_top,wall_shear_bottom,flow_rate,max_divergence,pressure_gradient");
  while (std::getline(csv, row)) last = row;
  double t, ke, top, bottom, q, div;
  ASSERT_EQ(std::sscanf(last.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf", &t, &ke, &top, &bottom, &q, &div), 6) << last;
  EXPECT_EQ(t, 1.0);
  EXPECT_NEAR(top, 0.0, 1e-12);
  EXPECT_NEAR(bottom, 2.0, 1e-12);
  EXPECT_LT(div, 1e-12);
  EXPECT_NE(read(dir / "pois" / "summary.json").find("\"status\": \"finished\""), std::string::npos);
}

TEST_F(Cli, ResumedRunIsBitwiseIdenticalToAnUninterruptedOne) {
  // 32 steps in one go, against 18 steps (not a multiple of the output and
  // snapshot intervals), then resume extended to 32 steps.
  const std::string common = " --threads 2 --set grid.cells=[32,32,32] --set domain.size=[8.0,8.0,8.0] --set capsule[0].level=3"
                             " --set time.dt=0.015625 --set output.every=4 --set output.membranes_every=8";
  ASSERT_EQ(capsflow("run --out " + (dir / "whole").string() + common + " --set time.t_end=0.5").code, 0);
  ASSERT_EQ(capsflow("run --out " + (dir / "parts").string() + common + " --set time.t_end=0.28125").code, 0);
  EXPECT_TRUE(fs::exists(dir / "parts" / "checkpoint" / "step_000000018.h5"));
  auto r = capsflow("resume " + (dir / "parts").string() + " --threads 2 --set time.t_end=0.5");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(read(dir / "parts" / "capsules.csv"), read(dir / "whole" / "capsules.csv"));
  EXPECT_EQ(read(dir / "parts" / "fluid.csv"), read(dir / "whole" / "fluid.csv"));
  EXPECT_EQ(read(dir / "parts" / "capsules.xdmf"), read(dir / "whole" / "capsules.xdmf"));
  EXPECT_NE(read(dir / "parts" / "config.toml").find("t_end = 0.5"), std::string::npos);
  EXPECT_NE(read(dir / "parts" / "summary.json").find("\"steps\": 32"), std::string::npos);
  // Only t_end may change; a changed configuration is refused.
  EXPECT_EQ(capsflow("resume " + (dir / "parts").string() + " --set capsule[0].G=0.2").code, 2);
  std::string cfg = read(dir / "parts" / "config.toml");
  cfg.replace(cfg.find("G = 0.1"), 7, "G = 0.2");
  std::ofstream(dir / "parts" / "config.toml") << cfg;
  auto changed = capsflow("resume " + (dir / "parts").string() + " --set time.t_end=0.75");
  EXPECT_EQ(changed.code, 2);
  EXPECT_OUTPUT_HAS(changed, "another configuration");
}

// A channel at a held flow rate (docs/channel.md): fluid.csv carries the pressure gradient, the flow
// rate stays at the laminar one; a run directory written by a version without the
// pressure_gradient column resumes with the new header, its old rows padded with an empty cell.
TEST_F(Cli, ChannelAtAHeldFlowRateAndAnOlderFluidCsvResumed) {
  const std::string example = std::string(CAPSFLOW_SOURCE_DIR) + "/examples/channel_capsule.toml";
  const fs::path run = dir / "channel";
  auto r = capsflow("run " + example + " --out " + run.string() +
                    " --no-plots --set flow.drive=flow_rate --set time.t_end=1 --set output.every=8");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(read(run / "log.txt").find("base flow: plane Poiseuille flow, walls at rest, -dp/dx = 0.25"), std::string::npos);
  std::istringstream csv(read(run / "fluid.csv"));
  std::string header, row;
  std::getline(csv, header);
  ASSERT_EQ(header, "t,kinetic_energy,wall_shear_top,wall_shear_bottom,flow_rate,max_divergence,pressure_gradient");
  const double laminar = 8.0 * 8.0 / 6 + 0.25 * 8.0 * 0.25 * 0.25 / 6;
  int rows = 0;
  while (std::getline(csv, row)) {
    double t, ke, top, bottom, q, div, G;
    ASSERT_EQ(std::sscanf(row.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf", &t, &ke, &top, &bottom, &q, &div, &G), 7) << row;
    EXPECT_NEAR(q, laminar, 1e-12 * laminar) << row;
    if (t > 0) {
      EXPECT_GT(G, 0.25) << row;
    }
    ++rows;
  }
  EXPECT_EQ(rows, 5);  // t = 0, 0.25, 0.5, 0.75, 1
  // The same directory as an older version wrote it: six columns.
  std::istringstream in(read(run / "fluid.csv"));
  std::string old, line;
  while (std::getline(in, line)) old += line.substr(0, line.rfind(',')) + "\n";
  std::ofstream(run / "fluid.csv") << old;
  r = capsflow("resume " + run.string() + " --no-plots --set time.t_end=1.5");
  ASSERT_EQ(r.code, 0) << r.output;
  std::istringstream resumed(read(run / "fluid.csv"));
  std::getline(resumed, header);
  EXPECT_EQ(header, "t,kinetic_energy,wall_shear_top,wall_shear_bottom,flow_rate,max_divergence,pressure_gradient");
  int padded = 0, full = 0;
  while (std::getline(resumed, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 6) << line;
    (line.back() == ',' ? padded : full)++;
  }
  EXPECT_EQ(padded, 5);
  EXPECT_EQ(full, 2);  // t = 1.25, 1.5
}

// The rows of a time series after time t0 (the header dropped).
std::string rows_after(const std::string& csv, double t0) {
  std::istringstream in(csv);
  std::string line, out;
  std::getline(in, line);
  while (std::getline(in, line))
    if (std::stod(line.substr(0, line.find(','))) > t0) out += line + "\n";
  return out;
}

TEST_F(Cli, ABranchStartsFromAnotherRunsCheckpointWithOtherSettings) {
  // 32 steps in one go; 18 steps, then a branch of those 18 to 32 steps. With the same settings the
  // branch is the exact continuation (rows after its start bitwise those of the whole run); with half
  // the time step it goes on from the same state (the first step Euler) to the same end.
  const std::string common = " --threads 1 --set grid.cells=[32,32,32] --set domain.size=[8.0,8.0,8.0] --set capsule[0].level=3"
                             " --set output.every=4 --set output.membranes_every=8";
  ASSERT_EQ(capsflow("run --no-plots --out " + (dir / "whole").string() + common + " --set time.dt=0.015625 --set time.t_end=0.5").code, 0);
  ASSERT_EQ(capsflow("run --no-plots --out " + (dir / "parts").string() + common + " --set time.dt=0.015625 --set time.t_end=0.28125").code, 0);
  const std::string ck = (dir / "parts" / "checkpoint" / "step_000000018.h5").string();
  auto same = capsflow("run --no-plots --out " + (dir / "same").string() + " --from " + ck + common +
                       " --set time.dt=0.015625 --set time.t_end=0.5");
  ASSERT_EQ(same.code, 0) << same.output;
  EXPECT_EQ(rows_after(read(dir / "same" / "capsules.csv"), 0.28125), rows_after(read(dir / "whole" / "capsules.csv"), 0.28125));
  EXPECT_NE(read(dir / "same" / "capsules.csv").find("\n0.28125,0,"), std::string::npos);  // its first row: the state it started from
  EXPECT_NE(read(dir / "same" / "log.txt").find("branched from " + ck + " (step 18, t = 0.28125, time step 0.015625, kept"),
            std::string::npos);
  // Half the step, from the run directory (its newest checkpoint).
  auto half = capsflow("run --no-plots --out " + (dir / "half").string() + " --from " + (dir / "parts").string() + common +
                       " --set time.dt=0.0078125 --set time.t_end=0.5");
  ASSERT_EQ(half.code, 0) << half.output;
  EXPECT_NE(read(dir / "half" / "log.txt").find("now 0.0078125: the first step is Euler"), std::string::npos);
  EXPECT_NE(read(dir / "half" / "summary.json").find("\"steps\": 64"), std::string::npos);
  const std::string halved = rows_after(read(dir / "half" / "capsules.csv"), 0.28125);
  EXPECT_NE(halved.find("\n0.5,0,"), std::string::npos);
  EXPECT_NE(halved, rows_after(read(dir / "whole" / "capsules.csv"), 0.28125));
  // A state that does not fit is refused before anything is created, naming what differs.
  const auto refused = [&](const std::string& name, const std::string& args, const std::string& says) {
    auto r = capsflow("run --no-plots --out " + (dir / name).string() + " --from " + ck + common + " --set time.t_end=0.5 " + args);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_OUTPUT_HAS(r, says);
    EXPECT_FALSE(fs::exists(dir / name)) << name;
  };
  refused("grid", "--set time.dt=0.015625 --set grid.cells=[32,16,32]", "its pressure field has 32768 values, this grid 16384; a branch keeps grid.cells");
  refused("mesh", "--set time.dt=0.015625 --set capsule[0].level=2", "capsule 0 has 642 control points in the checkpoint, 162 in this configuration");
  refused("step", "--set time.dt=0.01", "its time t = 0.28125 is not a whole number of this run's time steps (dt = 0.01)");
  refused("early", "--set time.dt=0.015625 --set time.t_end=0.25", "is not before time.t_end = 0.25");
  auto itself = capsflow("run --no-plots --force --out " + (dir / "parts").string() + " --from " + ck + common + " --set time.t_end=0.5");
  EXPECT_EQ(itself.code, 2) << itself.output;
  EXPECT_OUTPUT_HAS(itself, "is the run --from");
  EXPECT_TRUE(fs::exists(ck));
  auto missing = capsflow("run --no-plots --out " + (dir / "missing").string() + " --from " + (dir / "nothing.h5").string());
  EXPECT_EQ(missing.code, 3) << missing.output;
  EXPECT_OUTPUT_HAS(missing, "no such checkpoint file or run directory");
}

// `capsflow mesh`: the smallest angles of the control and limit-point triangles of each capsule in
// a checkpoint, from the run directory or a checkpoint file, against those of the run's start.
TEST_F(Cli, MeshReportsControlAndLimitAnglesOfACheckpoint) {
  const std::string run = (dir / "r").string();
  auto r = capsflow("run --out " + run + " --no-plots --threads 1 --set grid.cells=[16,16,16] --set domain.size=[8.0,8.0,8.0]"
                    " --set capsule[0].level=2 --set time.dt=0.004 --set time.t_end=0.4 --set checkpoint.every=50");
  ASSERT_EQ(r.code, 0) << r.output;
  auto m = capsflow("mesh " + run);
  ASSERT_EQ(m.code, 0) << m.output;
  EXPECT_OUTPUT_HAS(m, "(step 100, t = 0.4), 1 capsules");
  EXPECT_OUTPUT_HAS(m, "capsule   control     limit   start control   start limit");
  // The row of capsule 0: a level-2 icosphere starts with corner angles near 60 degrees whose limit
  // points (on a smaller sphere, along the same rays) give nearly the same; 100 steps of shear at
  // G = 0.1 change them a little, not to zero.
  std::istringstream rows(m.output.substr(m.output.find("start limit\n") + 12));
  int capsule = -1;
  double control = 0, limit = 0, start_control = 0, start_limit = 0;
  rows >> capsule >> control >> limit >> start_control >> start_limit;
  EXPECT_EQ(capsule, 0) << m.output;
  EXPECT_GT(start_control, 45.0);
  EXPECT_NEAR(start_limit, start_control, 1.0);
  EXPECT_GT(control, 0.5 * start_control);
  EXPECT_NE(control, start_control) << "the sheared state must be read, not the start";
  EXPECT_OUTPUT_HAS(m, "  median ");
  // The same checkpoint named as a file: the same table.
  auto f = capsflow("mesh " + (dir / "r" / "checkpoint" / "step_000000100.h5").string());
  ASSERT_EQ(f.code, 0) << f.output;
  EXPECT_EQ(f.output.substr(f.output.find('\n')), m.output.substr(m.output.find('\n')));
  auto bad = capsflow("mesh " + (dir / "none").string());
  EXPECT_NE(bad.code, 0);
  EXPECT_OUTPUT_HAS(bad, "neither a run directory nor a checkpoint file");
}

TEST_F(Cli, AnUnstableStepIsTakenAgainInSubSteps) {
  // dt = 0.1875 is 12 times the estimate: the first step moves a marker more than half a cell. The
  // run goes back to the state after its last output (the start), takes the steps in two halves
  // for time.substep_window = 1 (5 steps), then whole steps again, and finishes.
  const std::string common = " --no-plots --threads 1 --set grid.cells=[32,32,32] --set domain.size=[8.0,8.0,8.0]"
                             " --set capsule[0].level=3 --set output.every=1 --set time.t_end=3.0";
  auto r = capsflow("run --out " + (dir / "whole").string() + common + " --set time.dt=0.1875");
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string log = read(dir / "whole" / "log.txt");
  EXPECT_NE(log.find("retry 1: the run went unstable at step 1 (t = 0): capsule 0 control point"), std::string::npos) << log;
  EXPECT_NE(log.find("back to step 0 (t = 0), on with 2 sub-steps per step for 1 shear-rate times"), std::string::npos) << log;
  EXPECT_NE(log.find("step 5 (t = 0.9375): whole steps from here"), std::string::npos) << log;
  EXPECT_EQ(log.find("retry 2:"), std::string::npos) << log;
  // Every row once, in order, to the end.
  const std::string rows = rows_after(read(dir / "whole" / "capsules.csv"), -1.0);
  EXPECT_EQ(std::count(rows.begin(), rows.end(), '\n'), 17);
  EXPECT_NE(rows.find("\n3,0,"), std::string::npos);
  // Stopped inside the window (the checkpoint at step 3 holds 2 sub-steps, 2 steps to go) and resumed: bitwise the same.
  ASSERT_EQ(capsflow("run --out " + (dir / "parts").string() + common + " --set time.dt=0.1875 --set time.t_end=0.5625").code, 0);
  ASSERT_EQ(capsflow("resume --no-plots --threads 1 " + (dir / "parts").string() + " --set time.t_end=3.0").code, 0);
  EXPECT_EQ(read(dir / "parts" / "capsules.csv"), read(dir / "whole" / "capsules.csv"));
  // Without the retries the same run stops on the first step.
  auto stop = capsflow("run --out " + (dir / "stop").string() + common + " --set time.dt=0.1875 --set time.on_instability=stop");
  EXPECT_EQ(stop.code, 4) << stop.output;
  EXPECT_OUTPUT_HAS(stop, "the run went unstable at step 1");
  // dt = 0.3 with no output before the end: the trouble comes back each time the sub-steps are
  // halved, and the state to go back to is still the start, so each retry from it is finer (2, 4,
  // 8) until time.max_substeps = 8 is passed: then it stops.
  auto hopeless = capsflow("run --out " + (dir / "hopeless").string() + common +
                           " --set time.dt=0.3 --set output.every=100 --set time.max_substeps=8");
  EXPECT_EQ(hopeless.code, 4) << hopeless.output;
  EXPECT_OUTPUT_HAS(hopeless, "retried with up to 8 sub-steps per step (time.max_substeps = 8) without getting past it");
  EXPECT_OUTPUT_HAS(hopeless, "a control mesh has folded rather than the step being too long: capsflow mesh ");
  EXPECT_NE(read(dir / "hopeless" / "log.txt").find("on with 8 sub-steps per step"), std::string::npos);
  auto odd = capsflow("run --dry-run --set time.max_substeps=6");
  EXPECT_EQ(odd.code, 2) << odd.output;
  EXPECT_OUTPUT_HAS(odd, "time.max_substeps = 6 must be a power of two");
}

// --- Refused up front, each naming the key and the fix ----------------------

TEST_F(Cli, AGridThatCannotFitInMemoryIsRefusedBeforeAllocating) {
  auto r = capsflow("run --out " + (dir / "huge").string() + " --set grid.cells=[4096,4096,4096]");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_OUTPUT_HAS(r, "grid.cells = [4096, 4096, 4096] needs at least ");
  EXPECT_OUTPUT_HAS(r, "use fewer cells (grid.cells)");
  EXPECT_FALSE(fs::exists(dir / "huge"));
  auto plan = capsflow("run --dry-run --out " + (dir / "plan").string() + " --set grid.cells=[4096,4096,4096]");
  EXPECT_EQ(plan.code, 0) << plan.output;
  EXPECT_OUTPUT_HAS(plan, "memory   at least 2");  // 6.9e10 cells x 352 B (320 + the retry snapshot's 4 doubles): 24 TB
  EXPECT_OUTPUT_HAS(plan, "refuses this grid on this machine");
  EXPECT_OUTPUT_HAS(capsflow("run --dry-run --out " + (dir / "small").string()), "memory   at least 92.3 MB");  // 64^3 x 352 B
  EXPECT_OUTPUT_HAS(capsflow("run --dry-run --out " + (dir / "stop").string() + " --set time.on_instability=stop"),
                    "memory   at least 83.9 MB");  // 64^3 x 320 B: no snapshot to keep
}

TEST_F(Cli, ABodyForceWithCapsulesIsRefusedNotDropped) {
  // Only the fluid-only solver applies flow.body_force; a capsule run used to ignore it silently.
  auto r = capsflow("run --dry-run --out " + (dir / "bf").string() + " --set flow.body_force=[1.0,0.0,0.0]");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_OUTPUT_HAS(r, "flow.body_force = [1.0, 0.0, 0.0] is applied only to runs without capsules;");
  EXPECT_OUTPUT_HAS(r, "flow.base = \"poiseuille\"");
  EXPECT_FALSE(fs::exists(dir / "bf"));
}

TEST_F(Cli, CapsulesThatOverlapAtTheStartAreAConfigurationError) {
  auto same = capsflow("run --dry-run " + write("same.toml", "[[capsule]]\ncenter = [0.0, 0.0, 0.0]\n[[capsule]]\n"
                                                             "center = [0.0, 0.0, 0.0]\n"));
  EXPECT_EQ(same.code, 2) << same.output;
  EXPECT_OUTPUT_HAS(same, "same.toml:4:10: capsule[0] and capsule[1] overlap at the start: they have the same centre; "
                          "move capsule[1].center");
  // 1 a apart through the periodic boundary in x (Lx = 10): the unit spheres overlap by 1 a.
  auto wrapped = capsflow("run --dry-run --set capsule[0].center=[-4.5,0.0,0.0] --set capsule[1].center=[4.5,0.0,0.0]");
  EXPECT_EQ(wrapped.code, 2) << wrapped.output;
  EXPECT_OUTPUT_HAS(wrapped, "their centres are 1 a apart through the periodic boundary and their surfaces overlap by about 1 a");
  // Apart by a hair: accepted.
  EXPECT_EQ(capsflow("run --dry-run --out " + (dir / "apart").string() +
                     " --set capsule[0].center=[-1.05,0.0,0.0] --set capsule[1].center=[1.05,0.0,0.0]").code, 0);
}

TEST_F(Cli, ACapsuleLongerThanItsBoxIsWarnedInThePlan) {
  auto r = capsflow("run --dry-run --out " + (dir / "long").string() +
                    " --set domain.size=[6.3,10.0,10.0] --set capsule[0].shape=\"ellipsoid\" --set capsule[0].axes=[3.0,1.0,1.0]");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_OUTPUT_HAS(r, "warning: capsule[0] is 6 a long along x, and the periodic box 6.3 a: it is 0.3 a from its own "
                       "periodic image, within the kernel width 4 h = 0.394 a");
  EXPECT_OUTPUT_HAS(r, "enlarge domain.size[0]");
}

TEST_F(Cli, AbsurdDomainSizesAreRefusedByTheSchema) {
  for (const char* size : {"[1e-300,10.0,10.0]", "[10.0,1e300,10.0]"}) {
    auto r = capsflow(std::string("run --dry-run --set domain.size=") + size);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_OUTPUT_HAS(r, "domain.size");
    EXPECT_OUTPUT_HAS(r, "must be 0.01 <= x <= 10000");
  }
}

TEST_F(Cli, ASuspensionThatCannotFitIsRefusedAtOnce) {
  const auto start = std::chrono::steady_clock::now();
  auto r = capsflow("run --dry-run " + write("dense.toml", "[domain]\nsize = [16.0, 4.0, 16.0]\n[grid]\ncells = [64, 32, 64]\n"
                                                            "[suspension]\ncount = 200\n[[capsule]]\nshape = \"biconcave\"\n"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_OUTPUT_HAS(r, "200 capsules cannot be packed");
  EXPECT_OUTPUT_HAS(r, "lower suspension.count or suspension.volume_fraction, enlarge domain.size, or lower suspension.min_gap");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
}

TEST_F(Cli, ResumeEndsExactlyAtTEndOrRefusesIt) {
  const fs::path r = dir / "r";
  ASSERT_EQ(capsflow("run --no-plots --out " + r.string() + " --set grid.cells=[16,16,16] --set domain.size=[8.0,8.0,8.0]"
                     " --set capsule[0].level=2 --set time.dt=0.004 --set time.t_end=0.08").code, 0);
  auto before = capsflow("resume --no-plots " + r.string() + " --set time.t_end=0.04");
  EXPECT_EQ(before.code, 2) << before.output;
  EXPECT_OUTPUT_HAS(before, "--set time.t_end=0.04: the checkpoint is at t = 0.08 (step 20); a resumed run cannot end before it");
  auto between = capsflow("resume --no-plots " + r.string() + " --set time.t_end=0.101");
  EXPECT_EQ(between.code, 2) << between.output;
  EXPECT_OUTPUT_HAS(between, "the nearest ends are time.t_end=0.1 and time.t_end=0.104");
  // An emptied time series gets its header back.
  std::ofstream(r / "capsules.csv", std::ios::trunc).close();
  auto ok = capsflow("resume --no-plots " + r.string() + " --set time.t_end=0.1");
  ASSERT_EQ(ok.code, 0) << ok.output;
  EXPECT_NE(read(r / "summary.json").find("\"t\": 0.1,"), std::string::npos) << read(r / "summary.json");
  EXPECT_EQ(read(r / "capsules.csv").rfind("t,capsule,cx,", 0), 0u) << read(r / "capsules.csv").substr(0, 80);
}

TEST_F(Cli, SmallerCommandLineMistakesAreNamed) {
  auto unknown = capsflow("rn");
  EXPECT_EQ(unknown.code, 109) << unknown.output;
  EXPECT_OUTPUT_HAS(unknown, "unknown command 'rn'; the commands are run, resume");
  auto empty = capsflow("run --dry-run --out ''");
  EXPECT_EQ(empty.code, 2) << empty.output;
  EXPECT_OUTPUT_HAS(empty, "--out '': the run directory name is empty");
  auto key = capsflow("run --dry-run --set nosuch.key=1");
  EXPECT_EQ(key.code, 2) << key.output;
  EXPECT_OUTPUT_HAS(key, "--set nosuch.key=1: unknown section [nosuch]");
  auto axes = capsflow("surface --shape ellipsoid --axes 1,1,1 --level 2");  // the syntax of docs/subdivision.md
  EXPECT_EQ(axes.code, 0) << axes.output;
  for (const char* s : {"1e-300", "1e300"}) {
    auto stretch = capsflow(std::string("material --stretch ") + s);
    EXPECT_EQ(stretch.code, 2) << stretch.output;
    EXPECT_OUTPUT_HAS(stretch, "must be 0.1 <= stretch <= 10");
  }
}
