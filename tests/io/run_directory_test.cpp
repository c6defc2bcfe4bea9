// Catches: a run that overwrites an earlier one without --force, --force
// deleting something that is not a run directory capsflow made (no marker),
// or files in one that capsflow did not write, or leaving a half-replaced
// directory when the old run cannot be deleted; a second writer not refused
// while the lock is held; staging leftovers, and files seen half-written.
#include "capsflow/io/run_directory.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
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
  {
    auto first = RunDirectory::create(root / "run", "x = 1\n", false);
    std::ofstream(first.file("capsules.csv")) << "t\n";
    fs::create_directories(first.file("checkpoint"));
    std::ofstream(first.file("checkpoint") / "step_000000010.h5") << "...";
  }  // its lock is released with the last copy
  const auto dir = RunDirectory::create(root / "run/", "x = 2\n", true);
  EXPECT_EQ(read(dir.file("config.toml")), "x = 2\n");
  EXPECT_FALSE(fs::exists(dir.file("capsules.csv")));
  EXPECT_FALSE(fs::exists(dir.file("checkpoint")));
  EXPECT_TRUE(dir.warnings().empty());
  EXPECT_EQ(entries(), 1u) << "old run or staging directory left behind";
}

// The case: `run config.toml --out . --force` in a project folder.
TEST_F(RunDirectoryTest, ForceRefusesAFolderCapsflowDidNotMakeEvenWithAConfigToml) {
  const fs::path project = root / "project";
  fs::create_directories(project / "src");
  std::ofstream(project / "config.toml") << "[grid]\n";
  std::ofstream(project / "src" / "main.c") << "int main() {}\n";
  try {
    RunDirectory::create(project, "x = 1\n", true);
    FAIL() << "a project folder was replaced";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(".capsflow-run"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::exists(project / "src" / "main.c"));
  EXPECT_EQ(read(project / "config.toml"), "[grid]\n");
}

TEST_F(RunDirectoryTest, ForceRefusesARunHoldingForeignFilesAndNamesThem) {
  {
    const auto first = RunDirectory::create(root / "run", "x = 1\n", false);
    std::ofstream(first.file("notes.txt")) << "my notes";
    fs::create_directories(first.file("checkpoint"));
    std::ofstream(first.file("checkpoint") / "backup.tar") << "...";
  }
  try {
    RunDirectory::create(root / "run", "x = 2\n", true);
    FAIL() << "foreign files deleted";
  } catch (const IoError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("capsflow did not write: checkpoint/backup.tar, notes.txt"), std::string::npos) << m;
    EXPECT_NE(m.find("move them out or choose another --out"), std::string::npos) << m;
  }
  EXPECT_EQ(read(root / "run" / "notes.txt"), "my notes");
  EXPECT_EQ(read(root / "run" / "config.toml"), "x = 1\n");
}

TEST_F(RunDirectoryTest, ASecondWriterIsRefusedWithTheHoldersPid) {
  {
    const auto writing = RunDirectory::create(root / "run", "x = 1\n", false);
    for (const auto& second : {std::function<void()>([&] { RunDirectory::open(root / "run"); }),
                               std::function<void()>([&] { RunDirectory::create(root / "run", "x = 2\n", true); })}) {
      try {
        second();
        FAIL() << "second writer let in";
      } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find("is being written by capsflow process " + std::to_string(getpid())),
                  std::string::npos) << e.what();
      }
    }
    EXPECT_EQ(read(root / "run" / "config.toml"), "x = 1\n");
  }
  EXPECT_NO_THROW(RunDirectory::open(root / "run"));  // released with the writer
}

// "Complete or absent": an old run that cannot be deleted is refused before
// anything changes. Permissions do not bind root, so the attempt runs as nobody.
TEST_F(RunDirectoryTest, ForceOverAReadOnlyRunRefusesAndKeepsItWhole) {
  { const auto old = RunDirectory::create(root / "run", "x = 1\n", false); }
  std::ofstream(root / "run" / "summary.json") << "{}";
  if (geteuid() == 0) {
    for (const auto& e : fs::recursive_directory_iterator(root)) ASSERT_EQ(chown(e.path().c_str(), 65534, 65534), 0);
    ASSERT_EQ(chown(root.c_str(), 65534, 65534), 0);
  }
  fs::permissions(root / "run", fs::perms::owner_write | fs::perms::group_write | fs::perms::others_write, fs::perm_options::remove);
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        if (geteuid() == 0 && (setgid(65534) != 0 || setuid(65534) != 0)) std::exit(3);
        try {
          RunDirectory::create(root / "run", "x = 2\n", true);
        } catch (const IoError& e) {
          std::fprintf(stderr, "%s\n", e.what());
          std::exit(0);
        }
        std::exit(1);
      },
      ::testing::ExitedWithCode(0), "is not writable, so the old run could not be deleted; make it writable");
  fs::permissions(root / "run", fs::perms::owner_write, fs::perm_options::add);
  EXPECT_EQ(read(root / "run" / "config.toml"), "x = 1\n");
  EXPECT_EQ(read(root / "run" / "summary.json"), "{}");
  EXPECT_EQ(entries(), 1u) << "a half-made directory left behind";
}

// A run written before the marker existed (plan, config, log whose first line is capsflow's
// version line) is replaced, so that `make demo` over an old runs/demo works; one that also
// holds a foreign file is still refused. Catches: old runs blocking --force for ever, and the
// old-run rule letting --force delete a user's file.
TEST_F(RunDirectoryTest, ForceReplacesAnUnmarkedOldRunButNothingForeign) {
  const auto old_run = [&](const fs::path& d) {
    fs::create_directories(d);
    std::ofstream(d / "plan.txt") << "plan\n";
    std::ofstream(d / "config.toml") << "[grid]\n";
    std::ofstream(d / "log.txt") << "2026-12-17T15:17:51Z  capsflow 0.1.0 (git 95e6628d15e0), GCC 12.2.0\n";
    std::ofstream(d / "capsules.csv") << "t\n";
  };
  old_run(root / "old");
  EXPECT_NO_THROW(RunDirectory::create(root / "old", "x = 1\n", true));
  EXPECT_FALSE(fs::exists(root / "old" / "capsules.csv"));
  old_run(root / "old_with_notes");
  std::ofstream(root / "old_with_notes" / "notes.md") << "mine\n";
  EXPECT_THROW(RunDirectory::create(root / "old_with_notes", "x = 1\n", true), IoError);
  EXPECT_TRUE(fs::exists(root / "old_with_notes" / "notes.md"));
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
  // config.toml, summary.json, the marker and the lock
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), {}), 4) << "temporary file left behind";
}

TEST(DefaultRunPath, StemAndTimestamp) {
  const auto p = default_run_path("pair_spheres");
  EXPECT_EQ(p.parent_path(), fs::path("runs"));
  EXPECT_EQ(p.filename().string().rfind("pair_spheres-", 0), 0u);
  EXPECT_EQ(p.filename().string().size(), std::string("pair_spheres-20261214-003000").size());
}
