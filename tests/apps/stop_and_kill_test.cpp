// Stopping and killing a running capsule run: the real binary, signalled from
// here. Catches: SIGTERM that kills the run without a checkpoint, a stopped run
// that does not say "stopped" or how to resume, a resumed run that differs from
// an uninterrupted one (capsules.csv and the XDMF series byte for byte), and,
// after kill -9 at several moments (writes of snapshots included), a run
// directory with a file that does not open or parse, or a run that cannot be
// resumed to its end.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "capsflow/io/hdf5_file.hpp"
#include "capsflow_process.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using namespace capsflow_test;

namespace {
class StopAndKill : public ProcessTest {};
}  // namespace

TEST_F(StopAndKill, SigtermCheckpointsAndResumeMatchesAnUninterruptedRun) {
  ASSERT_EQ(run(with({"run", "--out", (dir / "whole").string()}, case_args()), dir / "whole.log"), 0) << read(dir / "whole.log");

  const fs::path parts = dir / "parts";
  const pid_t pid = spawn(with({"run", "--out", parts.string()}, case_args()), dir / "parts.log");
  // Stop it off the checkpoint and output schedules, a while into the run.
  ASSERT_TRUE(wait_until(pid, [&] { return fs::exists(parts / "capsules.csv") && lines(parts / "capsules.csv") > 9; }))
      << "the run ended before it could be stopped: " << read(dir / "parts.log");
  kill(pid, SIGTERM);
  EXPECT_EQ(wait_for(pid), 143) << read(dir / "parts.log");
  const std::string out = read(dir / "parts.log");
  EXPECT_NE(out.find("stopped by SIGTERM at step "), std::string::npos) << out;
  EXPECT_NE(out.find("capsflow resume " + parts.string()), std::string::npos) << out;
  EXPECT_TRUE(has_checkpoint(parts));
  EXPECT_NE(read(parts / "summary.json").find("\"status\": \"stopped\""), std::string::npos) << read(parts / "summary.json");
  EXPECT_NE(read(parts / "log.txt").find("stopped by SIGTERM"), std::string::npos);
  EXPECT_LT(lines(parts / "capsules.csv"), lines(dir / "whole" / "capsules.csv"));

  ASSERT_EQ(run({"resume", parts.string(), "--threads", "1", "--no-plots"}, dir / "resume.log"), 0) << read(dir / "resume.log");
  EXPECT_EQ(read(parts / "capsules.csv"), read(dir / "whole" / "capsules.csv"));
  EXPECT_EQ(read(parts / "fluid.csv"), read(dir / "whole" / "fluid.csv"));
  EXPECT_EQ(read(parts / "capsules.xdmf"), read(dir / "whole" / "capsules.xdmf"));
  EXPECT_EQ(read(parts / "fields.xdmf"), read(dir / "whole" / "fields.xdmf"));
  EXPECT_NE(read(parts / "summary.json").find("\"status\": \"finished\""), std::string::npos);
}

TEST_F(StopAndKill, SigintStopsWithCode130) {
  const fs::path r = dir / "r";
  const pid_t pid = spawn(with({"run", "--out", r.string()}, case_args()), dir / "r.log");
  ASSERT_TRUE(wait_until(pid, [&] { return fs::exists(r / "capsules.csv") && lines(r / "capsules.csv") > 3; }));
  kill(pid, SIGINT);
  EXPECT_EQ(wait_for(pid), 130) << read(dir / "r.log");
  EXPECT_TRUE(has_checkpoint(r));
  EXPECT_NE(read(r / "summary.json").find("\"signal\": \"SIGINT\""), std::string::npos);
}

TEST_F(StopAndKill, KillNineAtAnyMomentLeavesNothingCorrupt) {
  const fs::path r = dir / "r";
  pid_t pid = spawn(with({"run", "--out", r.string()}, case_args()), dir / "run.log");
  ASSERT_TRUE(wait_until(pid, [&] { return has_checkpoint(r); })) << read(dir / "run.log");
  kill(pid, SIGKILL);
  EXPECT_EQ(wait_for(pid), 128 + SIGKILL);
  expect_intact(r);
  // Resume and kill again at different moments of the time loop (snapshots are
  // written every 10 steps, so some kills land in writes); the first kill is in set-up.
  for (const int ms : {-1, 0, 13, 37, 71, 160}) {
    pid = spawn({"resume", r.string(), "--threads", "1", "--no-plots"}, dir / "resume.log");
    if (ms >= 0) {
      // The loop is running once the rewritten capsules.csv has grown by a row.
      const std::size_t before = lines(r / "capsules.csv");
      wait_until(pid, [&] { return lines(r / "capsules.csv") > before; });
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(std::max(ms, 0)));
    kill(pid, SIGKILL);
    wait_for(pid);
    expect_intact(r);
  }
  ASSERT_EQ(run({"resume", r.string(), "--threads", "1", "--no-plots"}, dir / "last.log"), 0) << read(dir / "last.log");
  expect_intact(r);
  EXPECT_NE(read(r / "summary.json").find("\"status\": \"finished\""), std::string::npos);
  EXPECT_NE(read(r / "summary.json").find("\"steps\": 120"), std::string::npos) << read(r / "summary.json");
}

// A run stopped by a blow-up check (here the volume check with a tiny limit and
// the volume correction off: the immersed boundary then changes this capsule's
// volume by 1e-5 between steps 60 and 80) keeps its checkpoints and outputs
// intact and says what, where, when.
TEST_F(StopAndKill, BlowUpKeepsTheLastGoodCheckpointAndOutputs) {
  const fs::path r = dir / "r";
  auto args = with({"run", "--out", r.string()}, case_args());
  args.insert(args.end(), {"--set", "time.max_volume_change=1e-5", "--set", "checkpoint.every=20", "--set",
                           "correction.volume=false"});
  EXPECT_EQ(run(args, dir / "r.log"), 4) << read(dir / "r.log");
  const std::string out = read(dir / "r.log");
  EXPECT_NE(out.find("capsule 0 changed its volume by -"), std::string::npos) << out;
  EXPECT_NE(out.find("time.max_volume_change = 0.001 %"), std::string::npos) << out;
  EXPECT_NE(read(r / "summary.json").find("\"status\": \"failed\""), std::string::npos);
  EXPECT_TRUE(fs::exists(r / "checkpoint" / "step_000000060.h5"));
  expect_intact(r);
}
