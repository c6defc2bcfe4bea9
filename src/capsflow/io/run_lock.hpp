#pragma once
// The lock of a run directory: RUN/.capsflow-lock, held with flock(2) by the
// one process that writes the run (run or resume) for as long as it lives, its
// pid written inside. A second writer is refused with that pid instead of
// mixing its files with the first one's. The kernel drops the lock when the
// holder ends, however it ends (kill -9 included), so a stale lock file never
// blocks a later resume.
#include <filesystem>
#include <memory>

namespace capsflow::io {

class RunLock {
 public:
  // Locks `dir` (creating the lock file); IoError naming the holder's pid if
  // another process holds it.
  static std::shared_ptr<RunLock> acquire(const std::filesystem::path& dir);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  explicit RunLock(int fd) : fd_(fd) {}
  int fd_;
};

inline constexpr const char* run_lock_name = ".capsflow-lock";

}  // namespace capsflow::io
