// Writes that fail during a capsule run: the real binary under a file-size
// limit (ulimit -f, as a full disk) and with the test hook CAPSFLOW_FAIL_WRITE
// failing the N-th write of one file (io/write_check.hpp). Catches: a crash
// (exit 139) or exit 0 instead of exit code 6 with a message naming the file;
// a damaged checkpoint kept and the good one before it deleted; and a run
// directory from which `resume` does not give the uninterrupted run bit for bit.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <string>
#include <vector>

#include "capsflow_process.hpp"

namespace fs = std::filesystem;
using namespace capsflow_test;

namespace {

class WriteFailure : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root = fs::temp_directory_path() / ("capsflow_write_failure_" + std::to_string(getpid()));
    fs::remove_all(root);
    fs::create_directories(root);
    straight_code = run(with({"run", "--out", (root / "straight").string()}, case_args()), root / "straight.log");
  }
  static void TearDownTestSuite() { fs::remove_all(root); }
  void SetUp() override {
    ASSERT_EQ(straight_code, 0) << read(root / "straight.log");
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir = root / name.substr(name.rfind('/') + 1);
    fs::create_directories(dir);
  }

  // The resumed run's series equal the uninterrupted run's, byte for byte.
  void expect_resume_gives_the_straight_run(const fs::path& r) const {
    ASSERT_EQ(run({"resume", r.string(), "--threads", "1", "--no-plots"}, dir / "resume.log"), 0) << read(dir / "resume.log");
    for (const char* f : {"capsules.csv", "fluid.csv", "capsules.xdmf", "fields.xdmf"})
      EXPECT_EQ(read(r / f), read(root / "straight" / f)) << f;
    EXPECT_NE(read(r / "summary.json").find("\"status\": \"finished\""), std::string::npos);
  }

  static inline fs::path root;
  static inline int straight_code = -1;
  fs::path dir;
};

struct Fault {
  const char* hook;  // CAPSFLOW_FAIL_WRITE
  const char* file;  // the file the message must name, in the run directory
};

class WriteFailureOf : public WriteFailure, public ::testing::WithParamInterface<Fault> {};

}  // namespace

// Each kind of file the run writes (checkpoints, the time series, the XDMF
// series, snapshots, summary.json), failing after the first checkpoint.
TEST_P(WriteFailureOf, StopsWithCode6NamingTheFileAndKeepsAStateResumeContinuesExactly) {
  const fs::path r = dir / "r";
  ChildSetup setup;
  setup.fail_write = GetParam().hook;
  EXPECT_EQ(run(with({"run", "--out", r.string()}, case_args()), dir / "run.log", setup), 6) << read(dir / "run.log");
  const std::string out = read(dir / "run.log");
  EXPECT_NE(out.find("capsflow: write error: cannot write '" + (r / GetParam().file).string() + "'"), std::string::npos) << out;
  EXPECT_NE(out.find("capsflow resume " + r.string()), std::string::npos) << out;
  EXPECT_NE(read(r / "summary.json").find("\"status\": \"failed\""), std::string::npos) << read(r / "summary.json");
  expect_intact(r);
  expect_resume_gives_the_straight_run(r);
}

INSTANTIATE_TEST_SUITE_P(
    EveryKindOfFile, WriteFailureOf,
    ::testing::Values(Fault{"checkpoint/step_:2:silent", "checkpoint/step_000000080.h5"},  // lost unnoticed: the read-back
                      Fault{"checkpoint/step_:2", "checkpoint/step_000000080.h5"},
                      Fault{"capsules.csv:12", "capsules.csv"}, Fault{"fluid.csv:12", "fluid.csv"},
                      Fault{"capsules.xdmf:6", "capsules.xdmf"}, Fault{"fields/step_:6", "fields/step_000050.h5"},
                      Fault{"summary.json:1", "summary.json"}),
    [](const ::testing::TestParamInfo<Fault>& fault) {
      std::string name = fault.param.hook;
      for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return name;
    });

// The reproduction: `ulimit -f` below the size of a checkpoint. The
// run must end with exit code 6 and the file's name, never a segfault, and
// leave only complete files.
TEST_F(WriteFailure, FileSizeLimitEndsTheRunWithCode6NotASegfault) {
  const fs::path r = dir / "r";
  ChildSetup setup;
  setup.file_size_limit = 60 * 1024;
  EXPECT_EQ(run(with({"run", "--out", r.string()}, case_args()), dir / "run.log", setup), 6) << read(dir / "run.log");
  const std::string out = read(dir / "run.log");
  EXPECT_NE(out.find("capsflow: write error: cannot write '" + r.string()), std::string::npos) << out;
  EXPECT_NE(read(r / "summary.json").find("\"status\": \"failed\""), std::string::npos) << read(r / "summary.json");
}
