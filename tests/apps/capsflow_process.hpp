#pragma once
// Running the real capsflow binary from a test: spawn it (optionally under a
// file-size limit, with an environment variable, or as the unprivileged user
// nobody), wait for it or for a condition while it runs, the small capsule
// case the process tests share, and the check that a run directory is intact.
#include <grp.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "capsflow/io/hdf5_file.hpp"

namespace capsflow_test {

namespace fs = std::filesystem;

inline std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::size_t lines(const fs::path& p) {
  const std::string s = read(p);
  return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}

// How the child starts: no limit and as this user by default.
struct ChildSetup {
  rlim_t file_size_limit = 0;             // bytes; 0: none. SIGXFSZ is ignored, so writes fail with EFBIG
  std::string fail_write;                 // CAPSFLOW_FAIL_WRITE for the child (io/write_check.hpp)
  bool as_nobody = false;                 // drop root to uid/gid 65534 (permissions then apply)
};

// Starts capsflow with `args` (stdout and stderr into `log`); returns its pid.
inline pid_t spawn(const std::vector<std::string>& args, const fs::path& log, const ChildSetup& setup = {}) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv{const_cast<char*>(CAPSFLOW_EXE)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (std::freopen(log.c_str(), "w", stdout) == nullptr) _exit(99);
    dup2(fileno(stdout), fileno(stderr));
    if (!setup.fail_write.empty()) setenv("CAPSFLOW_FAIL_WRITE", setup.fail_write.c_str(), 1);
    if (setup.file_size_limit > 0) {
      const rlimit r{setup.file_size_limit, setup.file_size_limit};
      signal(SIGXFSZ, SIG_IGN);
      if (setrlimit(RLIMIT_FSIZE, &r) != 0) _exit(97);
    }
    if (setup.as_nobody && geteuid() == 0 && (setgroups(0, nullptr) != 0 || setgid(65534) != 0 || setuid(65534) != 0)) _exit(96);
    execv(CAPSFLOW_EXE, argv.data());
    _exit(98);
  }
  return pid;
}

// Exit code, or 128 + signal for a killed process.
inline int wait_for(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

inline int run(const std::vector<std::string>& args, const fs::path& log, const ChildSetup& setup = {}) {
  return wait_for(spawn(args, log, setup));
}

// Waits (up to 60 s) until `ready` holds; false if the process ended first.
template <class Ready>
bool wait_until(pid_t pid, Ready ready) {
  using namespace std::chrono_literals;
  for (int i = 0; i < 6000; ++i) {
    if (ready()) return true;
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

inline bool has_checkpoint(const fs::path& run) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(run / "checkpoint", ec))
    if (e.path().extension() == ".h5") return true;
  return false;
}

// 16^3 cells, a level-2 capsule, 120 steps; snapshots of membranes and the
// whole fluid volume every 10 steps, checkpoints every 40.
inline std::vector<std::string> case_args(const std::string& extra_t_end = "time.t_end=0.48") {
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

inline std::vector<std::string> with(std::vector<std::string> head, const std::vector<std::string>& tail) {
  head.insert(head.end(), tail.begin(), tail.end());
  return head;
}

// Every HDF5 file of the run opens and has its main dataset; every CSV row has the
// header's number of fields, all numbers; every XDMF reference resolves.
inline void expect_intact(const fs::path& run) {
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

// A fresh directory per test, named after the suite and the test, removed after it.
class ProcessTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = fs::temp_directory_path() /
          ("capsflow_" + std::string(info->test_suite_name()) + "_" + std::to_string(getpid()) + "_" + info->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path dir;
};

}  // namespace capsflow_test
