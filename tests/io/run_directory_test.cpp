// Catches: a run that overwrites an earlier one without --force, --force
// deleting something that is not a run directory, staging leftovers, and
// files seen half-written.
#include "capsflow/io/run_directory.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "capsflow/core/error.hpp"

using namespace capsflow;
using namespace capsflow::io;
namespace fs = std::filesystem;

namespace {
class RunDirectoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root = fs::temp_directory_path() /
           ("capsflow_rundir_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root);
    fs::create_directories(root);
  }
  void TearDown() override { fs::remove_all(root); }
  static std::string read(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  // Entries of root other than the expected run directories.
  std::size_t entries() const { return static_cast<std::size_t>(std::distance(fs::directory_iterator(root), {})); }
  fs::path root;
};
}  // namespace

TEST_F(RunDirectoryTest, CreatesWithConfigAndNothingElseAround) {
  const auto dir = RunDirectory::create(root / "a" / "run1", "x = 1\n", false);
  EXPECT_EQ(read(dir.file("config.toml")), "x = 1\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(root / "a"), {}), 1) << "staging directory left behind";
}

TEST_F(RunDirectoryTest, RefusesExistingWithoutForce) {
  RunDirectory::create(root / "run", "x = 1\n", false);
  try {
    RunDirectory::create(root / "run", "x = 2\n", false);
    FAIL() << "existing run overwritten";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("--force"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read(root / "run" / "config.toml"), "x = 1\n");
}

TEST_F(RunDirectoryTest, ForceReplacesAPreviousRun) {
  auto first = RunDirectory::create(root / "run", "x = 1\n", false);
  std::ofstream(first.file("old_output.csv")) << "t\n";
  const auto dir = RunDirectory::create(root / "run/", "x = 2\n", true);
  EXPECT_EQ(read(dir.file("config.toml")), "x = 2\n");
  EXPECT_FALSE(fs::exists(dir.file("old_output.csv")));
  EXPECT_EQ(entries(), 1u) << "old run or staging directory left behind";
}

TEST_F(RunDirectoryTest, ForceNeverDeletesSomethingElse) {
  fs::create_directories(root / "precious");
  std::ofstream(root / "precious" / "thesis.tex") << "...";
  EXPECT_THROW(RunDirectory::create(root / "precious", "x = 1\n", true), IoError);
  EXPECT_TRUE(fs::exists(root / "precious" / "thesis.tex"));
  std::ofstream(root / "file.txt") << "...";
  EXPECT_THROW(RunDirectory::create(root / "file.txt", "x = 1\n", true), IoError);
  // An empty directory (e.g. made by a job scheduler) is fine.
  fs::create_directories(root / "empty");
  EXPECT_NO_THROW(RunDirectory::create(root / "empty", "x = 1\n", true));
}

TEST_F(RunDirectoryTest, OpenNeedsARunDirectory) {
  EXPECT_THROW(RunDirectory::open(root / "missing"), IoError);
  fs::create_directories(root / "plain");
  EXPECT_THROW(RunDirectory::open(root / "plain"), IoError);
  RunDirectory::create(root / "run", "x = 1\n", false);
  EXPECT_NO_THROW(RunDirectory::open(root / "run"));
}

TEST_F(RunDirectoryTest, AtomicWriteReplacesWholeFile) {
  const auto dir = RunDirectory::create(root / "run", "x = 1\n", false);
  dir.write_file_atomic("summary.json", "{\"a\": 1}");
  dir.write_file_atomic("summary.json", "{}");
  EXPECT_EQ(read(dir.file("summary.json")), "{}");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), {}), 2) << "temporary file left behind";
}

TEST(DefaultRunPath, StemAndTimestamp) {
  const auto p = default_run_path("pair_spheres");
  EXPECT_EQ(p.parent_path(), fs::path("runs"));
  EXPECT_EQ(p.filename().string().rfind("pair_spheres-", 0), 0u);
  EXPECT_EQ(p.filename().string().size(), std::string("pair_spheres-20261214-003000").size());
}
