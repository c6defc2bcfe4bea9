// Catches: log lines without timestamps, lines lost because they were not
// flushed, and a log that truncates an earlier one instead of appending.
#include "capsflow/io/run_log.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <cctype>
#include <string>

using namespace capsflow::io;
namespace fs = std::filesystem;

namespace {
// "YYYY-MM-DDTHH:MM:SSZ  text" (std::regex trips a GCC 12 warning under the sanitizers).
bool is_timestamped(const std::string& line, const std::string& text) {
  const std::string shape = "dddd-dd-ddTdd:dd:ddZ  ";
  if (line.size() != shape.size() + text.size() || line.substr(shape.size()) != text) return false;
  for (std::size_t i = 0; i < shape.size(); ++i)
    if (shape[i] == 'd' ? !std::isdigit(static_cast<unsigned char>(line[i])) : line[i] != shape[i]) return false;
  return true;
}
}  // namespace

TEST(RunLog, TimestampedFlushedAppended) {
  const fs::path dir = fs::temp_directory_path() / ("capsflow_log_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "log.txt";
  {
    RunLog log(file, false);
    log.write("first");
    // Readable before the log is closed: each line is flushed.
    std::ifstream in(file);
    std::string line;
    ASSERT_TRUE(std::getline(in, line));
    EXPECT_TRUE(is_timestamped(line, "first")) << line;
  }
  { RunLog(file, false).write("second"); }
  std::ifstream in(file);
  std::string a, b;
  std::getline(in, a);
  std::getline(in, b);
  EXPECT_NE(a.find("first"), std::string::npos);
  EXPECT_NE(b.find("second"), std::string::npos);
  fs::remove_all(dir);
}

TEST(RunLog, UnwritablePathIsAnIoError) {
  EXPECT_ANY_THROW(RunLog("/nonexistent/capsflow/log.txt", false));
}
