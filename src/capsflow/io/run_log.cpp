#include "capsflow/io/run_log.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <iostream>

#include "capsflow/core/error.hpp"
#include "capsflow/io/write_check.hpp"

namespace capsflow::io {

std::string utc_timestamp() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

RunLog::RunLog(const std::filesystem::path& path, bool echo) : path_(path), out_(path, std::ios::app), echo_(echo) {
  if (!out_) throw IoError(fmt::format("cannot open log file '{}': {}", path.string(), std::strerror(errno)));
}

void RunLog::write(const std::string& line) {
  out_ << utc_timestamp() << "  " << line << '\n';
  out_.flush();
  check_write(path_, static_cast<bool>(out_));
  if (echo_) std::cerr << line << '\n';
}

}  // namespace capsflow::io
