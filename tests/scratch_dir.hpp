#pragma once
// A fresh directory for one test, named after the test and this process (so that tests running at
// the same time never share one), removed when the test ends. Construct it inside a test or a
// fixture: the name is the running test's.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace capsflow_tests {

struct ScratchDir {
  std::filesystem::path path;
  explicit ScratchDir(const std::string& prefix)
      : path(std::filesystem::temp_directory_path() /
             (prefix + "_" + std::to_string(::getpid()) + "_" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
};

}  // namespace capsflow_tests
