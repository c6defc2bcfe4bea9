#pragma once
// log.txt of a run: one UTC-timestamped line per event, flushed at once so a
// crash loses nothing that was logged.
#include <filesystem>
#include <fstream>
#include <string>

namespace capsflow::io {

class RunLog {
 public:
  // Appends to `path` (created if needed); `echo` also copies lines to stderr.
  RunLog(const std::filesystem::path& path, bool echo);
  void write(const std::string& line);
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::ofstream out_;
  bool echo_;
};

// "2026-12-14T00:21:03Z"
std::string utc_timestamp();

}  // namespace capsflow::io
