// Catches: a write that does not reach its file (a file-size limit, as a full
// disk; the test hook CAPSFLOW_FAIL_WRITE) passing unnoticed or crashing the
// process (H5Writer closing a failed file a second time), a failed write
// leaving a file under its real name or losing the old content, and the hook
// failing another write than the N-th of the file it names.
#include "capsflow/io/write_check.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include "capsflow/core/error.hpp"
#include "capsflow/io/appended_file.hpp"
#include "capsflow/io/hdf5_file.hpp"
#include "capsflow/io/run_directory.hpp"

using namespace capsflow;
using namespace capsflow::io;
namespace fs = std::filesystem;

namespace {

// In the (death-test) child: files may not grow beyond `bytes` (ulimit -f),
// and SIGXFSZ is ignored so that write(2) fails with EFBIG, as on a full disk.
void limit_file_size(rlim_t bytes) {
  const rlimit r{bytes, bytes};
  setrlimit(RLIMIT_FSIZE, &r);
  std::signal(SIGXFSZ, SIG_IGN);
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class WriteCheck : public ::testing::Test {
 protected:
  void SetUp() override {
    GTEST_FLAG_SET(death_test_style, "threadsafe");  // each child a fresh process (the hook reads its variable once)
    dir = fs::temp_directory_path() /
          ("capsflow_write_" + std::to_string(getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path dir;
};

// Exits 0 if `write` throws a WriteError naming `file` and leaves nothing under that name.
template <class Write>
[[noreturn]] void expect_write_error(const fs::path& file, Write write) {
  try {
    write();
  } catch (const WriteError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    std::exit(e.file() == file.string() && !fs::exists(file) ? 0 : 2);
  }
  std::exit(1);
}

}  // namespace

TEST_F(WriteCheck, H5DatasetOverTheLimitIsAWriteErrorNotACrash) {
  const fs::path file = dir / "big.h5";
  EXPECT_EXIT(
      {
        limit_file_size(16384);
        expect_write_error(file, [&] {
          const std::vector<double> v(100000, 1.0);  // 800 kB: written through at once
          H5Writer h5(file);
          h5.write("/v", v.data(), v.size(), 1);
          h5.close();
        });
      },
      ::testing::ExitedWithCode(0), "cannot write '.*big.h5'");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), {}), 0) << "temporary file left behind";
}

TEST_F(WriteCheck, H5FileThatFailsOnlyWhenClosedIsAWriteErrorNotACrash) {
  const fs::path file = dir / "small.h5";
  EXPECT_EXIT(
      {
        limit_file_size(4096);
        expect_write_error(file, [&] {
          const std::vector<double> v(2000, 1.0);  // 16 kB: buffered by HDF5 until the flush at close
          H5Writer h5(file);
          for (int i = 0; i < 4; ++i) h5.write("/g/v" + std::to_string(i), v.data(), v.size(), 1);
          h5.close();
        });
      },
      ::testing::ExitedWithCode(0), "cannot write '.*small.h5'");
}

TEST_F(WriteCheck, AppendedFileOverTheLimitFailsAtItsFlush) {
  const fs::path file = dir / "series.csv";
  EXPECT_EXIT(
      {
        limit_file_size(4096);
        try {
          AppendedFile csv(file, false);
          for (int row = 0; row < 1000; ++row) {
            csv << "0.123456789,1.23456789,2.3456789\n";
            csv.flush();
          }
        } catch (const WriteError& e) {
          std::fprintf(stderr, "%s\n", e.what());
          std::exit(e.file() == file.string() ? 0 : 2);
        }
        std::exit(1);
      },
      ::testing::ExitedWithCode(0), "cannot write '.*series.csv'");
}

TEST_F(WriteCheck, AtomicWriteOverTheLimitKeepsTheOldContent) {
  const fs::path file = dir / "summary.json";
  write_file_atomic(file, "{\"status\": \"running\"}\n");
  EXPECT_EXIT(
      {
        limit_file_size(4096);
        try {
          write_file_atomic(file, std::string(100000, ' '));
        } catch (const WriteError& e) {
          std::fprintf(stderr, "%s\n", e.what());
          std::exit(0);
        }
        std::exit(1);
      },
      ::testing::ExitedWithCode(0), "cannot write '.*summary.json'");
  EXPECT_EQ(read(file), "{\"status\": \"running\"}\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), {}), 1) << "temporary file left behind";
}

TEST_F(WriteCheck, TheHookFailsTheNthWriteOfTheNamedFileOnly) {
  const fs::path file = dir / "capsules.csv", other = dir / "fluid.csv";
  EXPECT_EXIT(
      {
        setenv("CAPSFLOW_FAIL_WRITE", "capsules.csv:3", 1);
        AppendedFile a(file, false);
        AppendedFile b(other, false);
        for (int i = 0; i < 5; ++i) {
          b << "x\n";
          b.flush();  // never fails: another name
        }
        for (int i = 1; i <= 2; ++i) {
          a << "x\n";
          a.flush();
        }
        a << "x\n";
        try {
          a.flush();
        } catch (const WriteError& e) {
          std::fprintf(stderr, "%s\n", e.what());
          std::exit(e.file() == file.string() ? 0 : 2);
        }
        std::exit(1);
      },
      ::testing::ExitedWithCode(0), "cannot write '.*capsules.csv': the write failed \\(injected");
}
