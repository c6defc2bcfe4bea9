#include "capsflow/io/run_lock.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "capsflow/core/error.hpp"

namespace capsflow::io {

namespace {

// The pid the holder wrote into the lock file ("?" if it has not yet).
std::string holder_pid(int fd) {
  char buf[32] = {};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  std::string s = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s.empty() ? "?" : s;
}

}  // namespace

std::shared_ptr<RunLock> RunLock::acquire(const std::filesystem::path& dir) {
  const auto file = dir / run_lock_name;
  // O_CLOEXEC: a process capsflow starts (a plot, a campaign's case) must not inherit the lock.
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError(fmt::format("cannot open the lock file '{}': {}", file.string(), std::strerror(errno)));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    const std::string pid = holder_pid(fd);
    ::close(fd);
    if (err == EWOULDBLOCK)
      throw IoError(fmt::format("run directory '{}' is being written by capsflow process {} (it holds {}); wait for it to end "
                                "or stop it, or choose another --out",
                                dir.string(), pid, file.string()));
    throw IoError(fmt::format("cannot lock '{}': {}", file.string(), std::strerror(err)));
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    ::close(fd);
    throw WriteError(file.string(), std::string("cannot write the pid into it: ") + std::strerror(errno));
  }
  return std::shared_ptr<RunLock>(new RunLock(fd));
}

RunLock::~RunLock() { ::close(fd_); }

}  // namespace capsflow::io
