// What `--force` and a second writer may do to a run directory: the real
// binary. Catches: --force deleting a folder capsflow did not make (a project
// with a config.toml) or files in a run that capsflow did not write; a second
// `run --force` or `resume` mixing its files into a run that is still being
// written; and --force over a read-only old run leaving a half-made directory.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <string>

#include "capsflow_process.hpp"

namespace fs = std::filesystem;
using namespace capsflow_test;

namespace {
class RunDirectoryGuard : public ProcessTest {};
}  // namespace

TEST_F(RunDirectoryGuard, ForceInAProjectFolderRefusesAndNamesWhatIsThere) {
  const fs::path project = dir / "project";
  fs::create_directories(project / "src");
  std::ofstream(project / "config.toml") << "[time]\nt_end = 0.1\n";
  std::ofstream(project / "README") << "my project\n";
  std::ofstream(project / "src" / "main.c") << "int main() { return 0; }\n";
  EXPECT_EQ(run({"run", (project / "config.toml").string(), "--out", project.string(), "--force", "--dry-run"}, dir / "log"), 3);
  const std::string out = read(dir / "log");
  EXPECT_NE(out.find("was not made by capsflow (it has no .capsflow-run file) and holds README, config.toml, src"),
            std::string::npos) << out;
  EXPECT_NE(out.find("choose another --out"), std::string::npos) << out;
  EXPECT_EQ(read(project / "README"), "my project\n");
  EXPECT_TRUE(fs::exists(project / "src" / "main.c"));
}

TEST_F(RunDirectoryGuard, ASecondWriterIsRefusedWithThePidOfTheOneWriting) {
  const fs::path r = dir / "r";
  const auto args = case_args("time.t_end=4.8");  // long enough to be caught running
  pid_t first = spawn(with({"run", "--out", r.string()}, args), dir / "first.log");
  ASSERT_TRUE(wait_until(first, [&] { return fs::exists(r / "capsules.csv") && lines(r / "capsules.csv") > 3; }))
      << read(dir / "first.log");
  const std::string holder = "is being written by capsflow process " + std::to_string(first);
  EXPECT_EQ(run(with({"run", "--out", r.string(), "--force"}, args), dir / "second.log"), 3);
  EXPECT_NE(read(dir / "second.log").find(holder), std::string::npos) << read(dir / "second.log");
  EXPECT_EQ(run({"resume", r.string(), "--threads", "1", "--no-plots"}, dir / "resume.log"), 3);
  EXPECT_NE(read(dir / "resume.log").find(holder), std::string::npos) << read(dir / "resume.log");
  kill(first, SIGTERM);
  ASSERT_EQ(wait_for(first), 143) << read(dir / "first.log");

  // Two resumes of one run: the same.
  first = spawn({"resume", r.string(), "--threads", "1", "--no-plots"}, dir / "resume1.log");
  const std::size_t before = lines(r / "log.txt");
  ASSERT_TRUE(wait_until(first, [&] { return lines(r / "log.txt") > before; })) << read(dir / "resume1.log");
  EXPECT_EQ(run({"resume", r.string(), "--threads", "1", "--no-plots"}, dir / "resume2.log"), 3);
  EXPECT_NE(read(dir / "resume2.log").find("is being written by capsflow process " + std::to_string(first)), std::string::npos)
      << read(dir / "resume2.log");
  kill(first, SIGTERM);
  EXPECT_EQ(wait_for(first), 143) << read(dir / "resume1.log");
}

// Permissions do not bind root, so both runs are made as the user nobody.
TEST_F(RunDirectoryGuard, ForceOverAReadOnlyRunRefusesAndKeepsTheOldRunWhole) {
  fs::permissions(dir, fs::perms::all);
  const fs::path r = dir / "r";
  ChildSetup nobody;
  nobody.as_nobody = true;
  ASSERT_EQ(run({"run", "--dry-run", "--out", r.string()}, dir / "first.log", nobody), 0) << read(dir / "first.log");
  const std::string config = read(r / "config.toml");
  fs::permissions(r, fs::perms::owner_write | fs::perms::group_write | fs::perms::others_write, fs::perm_options::remove);
  EXPECT_EQ(run({"run", "--dry-run", "--force", "--out", r.string(), "--set", "time.t_end=1"}, dir / "second.log", nobody), 3);
  EXPECT_NE(read(dir / "second.log").find("is not writable, so the old run could not be deleted; make it writable"),
            std::string::npos) << read(dir / "second.log");
  EXPECT_EQ(read(r / "config.toml"), config);
  EXPECT_TRUE(fs::exists(r / "summary.json"));
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) entries += e.path().extension() != ".log";
  EXPECT_EQ(entries, 1u) << "a half-made run directory left behind";
  fs::permissions(r, fs::perms::owner_all, fs::perm_options::add);
}
