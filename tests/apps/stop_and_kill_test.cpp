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

namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t lines(const fs::path& p) {
  const std::string s = read(p);
  return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}

// Starts capsflow with `args` (stdout and stderr into `log`); returns its pid.
pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv{const_cast<char*>(CAPSFLOW_EXE)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (std::freopen(log.c_str(), "w", stdout) == nullptr) _exit(99);
    dup2(fileno(stdout), fileno(stderr));
    execv(CAPSFLOW_EXE, argv.data());
    _exit(98);
  }
  return pid;
}

// Exit code, or 128 + signal for a killed process.
int wait_for(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int run(const std::vector<std::string>& args, const fs::path& log) { return wait_for(spawn(args, log)); }

// Waits (up to 60 s) until `ready` holds; false if the process ended first.
template <class Ready>
bool wait_until(pid_t pid, Ready ready) {
  for (int i = 0; i < 6000; ++i) {
    if (ready()) return true;
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

bool has_checkpoint(const fs::path& run) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(run / "checkpoint", ec))
    if (e.path().extension() == ".h5") return true;
  return false;
}

// 16^3 cells, a level-2 capsule, 120 steps; snapshots of membranes and the
// whole fluid volume every 10 steps.
std::vector<std::string> case_args(const std::string& extra_t_end = "time.t_end=0.48") {
  std::vector<std::string> a{"--threads", "1", "--no-plots"};
  for (const char* s : {"grid.cells=[16,16,16]", "domain.size=[8.0,8.0,8.0]", "capsule[0].level=2", "time.dt=0.004",
                        "output.every=5", "output.membranes_every=10", "output.fields_every=10", "output.fields=\"volume\"",
                        "checkpoint.every=40", "checkpoint.minutes=0"}) {
    a.push_back("--set");
    a.push_back(s);
  }
  a.push_back("--set");
  a.push_back(extra_t_end);
  return a;
}

std::vector<std::string> with(std::vector<std::string> head, const std::vector<std::string>& tail) {
  head.insert(head.end(), tail.begin(), tail.end());
  return head;
}

// Every HDF5 file of the run opens and has its main dataset; every CSV row has the
// header's number of fields, all numbers; every XDMF reference resolves.
void expect_intact(const fs::path& run) {
  int h5 = 0;
  for (const auto& e : fs::recursive_directory_iterator(run)) {
    const fs::path& p = e.path();
    if (p.extension() == ".h5") {
      const std::string folder = p.parent_path().filename().string();
      const std::string dataset = folder == "capsules" ? "/capsule_0/points" : folder == "fields" ? "/pressure" : "/header";
      EXPECT_TRUE(capsflow::io::h5_dataset_exists(p, dataset)) << p;
      ++h5;
    }
  }
  EXPECT_GT(h5, 3);
  for (const char* csv : {"capsules.csv", "fluid.csv"}) {
    std::istringstream in(read(run / csv));
    std::string header;
    std::getline(in, header);
    const auto columns = std::count(header.begin(), header.end(), ',');
    std::size_t rows = 0;
    for (std::string line; std::getline(in, line); ++rows) {
      EXPECT_EQ(std::count(line.begin(), line.end(), ','), columns) << csv << ": " << line;
      std::istringstream fields(line);
      for (std::string f; std::getline(fields, f, ',');) {
        char* end = nullptr;
        std::strtod(f.c_str(), &end);
        EXPECT_TRUE(!f.empty() && *end == '\0') << csv << ": '" << f << "' in " << line;
      }
    }
    EXPECT_GE(rows, 9u) << csv;  // at least up to the first checkpoint (step 40, a row every 5 steps)
  }
  for (const char* xdmf : {"capsules.xdmf", "fields.xdmf"}) {
    const std::string text = read(run / xdmf);
    EXPECT_NE(text.find("</Xdmf>"), std::string::npos) << xdmf;
    for (std::size_t at = text.find("Format=\"HDF\">"); at != std::string::npos; at = text.find("Format=\"HDF\">", at + 1)) {
      const std::size_t body = at + 13, end = text.find("</DataItem>", body);
      const std::string ref = text.substr(body, end - body);
      const std::size_t colon = ref.find(':');
      EXPECT_TRUE(capsflow::io::h5_dataset_exists(run / ref.substr(0, colon), ref.substr(colon + 1))) << xdmf << ": " << ref;
    }
  }
}

class StopAndKill : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("capsflow_stop_" + std::to_string(getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path dir;
};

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
