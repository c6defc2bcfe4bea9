#include "capsflow/io/write_check.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <mutex>

#include "capsflow/core/error.hpp"

namespace fs = std::filesystem;

namespace capsflow::io {

namespace {

struct FaultPlan {
  std::string name;  // empty: no fault planned
  long nth = 0;
  bool silent = false;
  long seen = 0;  // matching writes so far
};

// CAPSFLOW_FAIL_WRITE=NAME:N[:silent], read once; a malformed value plans nothing.
FaultPlan read_plan() {
  FaultPlan p;
  const char* env = std::getenv("CAPSFLOW_FAIL_WRITE");
  if (env == nullptr) return p;
  const std::string s = env;
  const std::size_t colon = s.find(':');
  if (colon == std::string::npos || colon == 0) return p;
  const std::size_t second = s.find(':', colon + 1);
  p.nth = std::strtol(s.substr(colon + 1, second - colon - 1).c_str(), nullptr, 10);
  p.silent = second != std::string::npos && s.substr(second + 1) == "silent";
  if (p.nth > 0) p.name = s.substr(0, colon);
  return p;
}

enum class InjectedFault { none, loud, silent };

// Counts this write of `file` and says whether the test hook fails it.
InjectedFault injected_fault(const fs::path& file) {
  static std::mutex mutex;
  static FaultPlan plan = read_plan();
  const std::lock_guard<std::mutex> lock(mutex);
  if (plan.name.empty() || file.string().find(plan.name) == std::string::npos) return InjectedFault::none;
  if (++plan.seen != plan.nth) return InjectedFault::none;
  return plan.silent ? InjectedFault::silent : InjectedFault::loud;
}

// Zeros the second quarter of `file`, its size unchanged: the hole a lost
// write leaves, which only reading the data back can notice.
void damage_file(const fs::path& file) {
  std::error_code ec;
  const auto size = fs::file_size(file, ec);
  const int fd = ec ? -1 : ::open(file.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) return;
  const std::string zeros(size / 4, '\0');
  const ssize_t written = ::pwrite(fd, zeros.data(), zeros.size(), static_cast<off_t>(size / 4));
  (void)written;  // a test hook: nothing to report
  ::close(fd);
}

}  // namespace

void check_write(const fs::path& file, bool ok, const std::string& why, const fs::path& on_disk) {
  if (!ok) throw WriteError(file.string(), why);
  const InjectedFault fault = injected_fault(file);
  if (fault == InjectedFault::loud) throw WriteError(file.string(), "the write failed (injected by CAPSFLOW_FAIL_WRITE)");
  if (fault == InjectedFault::silent) damage_file(on_disk.empty() ? file : on_disk);
}

void sync_file(const fs::path& file) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  const bool ok = fd >= 0 && ::fsync(fd) == 0;
  const std::string why = ok ? "" : std::strerror(errno);
  if (fd >= 0) ::close(fd);
  if (!ok) throw WriteError(file.string(), "cannot flush it to the disk: " + why);
}

}  // namespace capsflow::io
