#include "capsflow/io/run_directory.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <fstream>
#include <random>
#include <system_error>

#include "capsflow/core/error.hpp"
#include "capsflow/io/write_check.hpp"

namespace fs = std::filesystem;

namespace capsflow::io {

namespace {

std::string unique_suffix() {
  std::random_device rd;
  return fmt::format("{}-{:08x}", ::getpid(), rd());
}

bool is_run_directory(const fs::path& p) { return fs::is_regular_file(p / "config.toml"); }

bool is_empty_directory(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p) && fs::is_empty(p, ec) && !ec;
}

[[noreturn]] void fail(const std::string& what, const std::error_code& ec) {
  throw IoError(fmt::format("{}: {}", what, ec.message()));
}

// Moves an old run out of the way, puts the new one in, then deletes the old.
void replace_directory(const fs::path& staging, const fs::path& target) {
  std::error_code ec;
  const fs::path old = target.parent_path() / fmt::format(".{}.old-{}", target.filename().string(), unique_suffix());
  fs::rename(target, old, ec);
  if (ec) fail(fmt::format("cannot move old run '{}' aside", target.string()), ec);
  fs::rename(staging, target, ec);
  if (ec) {
    std::error_code ignore;
    fs::rename(old, target, ignore);  // put the old run back
    fail(fmt::format("cannot create run directory '{}'", target.string()), ec);
  }
  fs::remove_all(old, ec);
  if (ec) fail(fmt::format("replaced '{}' but cannot delete the old run kept at '{}'", target.string(), old.string()), ec);
}

}  // namespace

void write_file_atomic(const fs::path& path, const std::string& content) {
  const fs::path tmp = path.parent_path() / fmt::format(".{}.tmp-{}", path.filename().string(), unique_suffix());
  try {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw WriteError(path.string(), fmt::format("cannot create '{}': {}", tmp.string(), std::strerror(errno)));
    out << content;
    out.close();  // flushes: a full disk shows here
    check_write(path, !out.fail());
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) throw WriteError(path.string(), fmt::format("cannot rename '{}' into place: {}", tmp.string(), ec.message()));
  } catch (...) {
    std::error_code ignore;
    fs::remove(tmp, ignore);  // the old content stays
    throw;
  }
}

RunDirectory RunDirectory::create(const fs::path& path_in, const std::string& config_toml, bool force) {
  const fs::path path = fs::absolute(path_in).lexically_normal();
  const fs::path target = path.has_filename() ? path : path.parent_path();  // drop a trailing '/'
  const bool exists = fs::exists(fs::symlink_status(target));
  if (exists && !force)
    throw IoError(fmt::format("run directory '{}' already exists; choose another --out or add --force to replace it",
                              path_in.string()));
  if (exists && !is_run_directory(target) && !is_empty_directory(target))
    throw IoError(fmt::format("'{}' exists and is not a capsflow run directory (no config.toml); "
                              "refusing to replace it even with --force",
                              path_in.string()));
  std::error_code ec;
  fs::create_directories(target.parent_path(), ec);
  if (ec) fail(fmt::format("cannot create '{}'", target.parent_path().string()), ec);

  const fs::path staging = target.parent_path() / fmt::format(".{}.tmp-{}", target.filename().string(), unique_suffix());
  fs::create_directory(staging, ec);
  if (ec) fail(fmt::format("cannot create '{}'", staging.string()), ec);
  try {
    io::write_file_atomic(staging / "config.toml", config_toml);
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
  if (exists) {
    replace_directory(staging, target);
  } else {
    fs::rename(staging, target, ec);  // fails if someone created it meanwhile
    if (ec) {
      std::error_code ignore;
      fs::remove_all(staging, ignore);
      fail(fmt::format("cannot create run directory '{}'", path_in.string()), ec);
    }
  }
  return RunDirectory(target);
}

RunDirectory RunDirectory::open(const fs::path& path) {
  if (!fs::is_directory(path)) throw IoError(fmt::format("run directory '{}' does not exist", path.string()));
  if (!is_run_directory(path))
    throw IoError(fmt::format("'{}' is not a capsflow run directory (it has no config.toml)", path.string()));
  return RunDirectory(fs::absolute(path).lexically_normal());
}

void RunDirectory::write_file_atomic(const std::string& name, const std::string& content) const {
  io::write_file_atomic(path_ / name, content);
}

fs::path default_run_path(const std::string& stem) {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", &tm);
  return fs::path("runs") / fmt::format("{}-{}", stem, buf);
}

}  // namespace capsflow::io
