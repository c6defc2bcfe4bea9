#include "capsflow/io/run_directory.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <fstream>
#include <random>
#include <system_error>

#include "capsflow/core/error.hpp"
#include "capsflow/io/run_contents.hpp"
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

std::string listed(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size() && i < 10; ++i) s += (i ? ", " : "") + names[i];
  if (names.size() > 10) s += fmt::format(" and {} more", names.size() - 10);
  return s;
}

std::vector<std::string> entries_of(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// A run directory written before the marker existed (2026-12-17): capsflow's plan, resolved
// configuration and log, whose first line is capsflow's version line. Replaced only if it also holds
// nothing but capsflow's files (below), so that `make demo` over an old runs/demo still works.
bool is_unmarked_old_run(const fs::path& dir) {
  if (!fs::exists(dir / "plan.txt") || !fs::exists(dir / "config.toml")) return false;
  std::ifstream log(dir / "log.txt");
  std::string first;
  std::getline(log, first);
  return first.find("Z  capsflow ") != std::string::npos;  // "<UTC time>  capsflow <version> ..."
}

// What --force may replace: a directory capsflow made (its marker), that no
// other process is writing (its lock, held from here until it is deleted),
// holding only capsflow's own files, all of which this process can delete
// (so that the replacement cannot stop half way). Anything else is refused
// before anything changes.
std::shared_ptr<RunLock> check_replaceable(const fs::path& target, const fs::path& shown) {
  const std::string refuse = "refusing to replace it even with --force";
  if (!fs::is_directory(target))
    throw IoError(fmt::format("'{}' exists and is not a directory; {}: choose another --out", shown.string(), refuse));
  if (!has_run_marker(target) && !is_unmarked_old_run(target))
    throw IoError(fmt::format("'{}' was not made by capsflow (it has no {} file) and holds {}; {}: choose another --out",
                              shown.string(), run_marker_name, listed(entries_of(target)), refuse));
  if (const auto dir = undeletable_directory(target))
    throw IoError(fmt::format("cannot replace '{}' with --force: '{}' is not writable, so the old run could not be deleted; "
                              "make it writable (chmod -R u+w '{}') or choose another --out",
                              shown.string(), dir->string(), target.string()));
  auto lock = RunLock::acquire(target);
  if (const auto foreign = foreign_entries(target); !foreign.empty())
    throw IoError(fmt::format("'{}' holds files capsflow did not write: {}; {}: move them out or choose another --out",
                              shown.string(), listed(foreign), refuse));
  return lock;
}

// Moves an old run out of the way, puts the new one in, then deletes the old;
// returns a warning if the old one could not be deleted in full.
std::string replace_directory(const fs::path& staging, const fs::path& target) {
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
  // The new run is complete and goes on: what is left of the old one is only reported.
  return ec ? fmt::format("could not delete all of the replaced run, left at '{}': {}", old.string(), ec.message()) : "";
}

// The marker that makes a directory one --force may replace later.
std::string marker_text() {
  return "This directory is a capsflow run directory; `capsflow run --force` may replace it\n"
         "(and only the files capsflow writes). Do not put other files here.\n";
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
  const std::shared_ptr<RunLock> old_lock = exists && !is_empty_directory(target) ? check_replaceable(target, path_in) : nullptr;
  std::error_code ec;
  fs::create_directories(target.parent_path(), ec);
  if (ec) fail(fmt::format("cannot create '{}'", target.parent_path().string()), ec);

  const fs::path staging = target.parent_path() / fmt::format(".{}.tmp-{}", target.filename().string(), unique_suffix());
  fs::create_directory(staging, ec);
  if (ec) fail(fmt::format("cannot create '{}'", staging.string()), ec);
  RunDirectory dir(target);
  try {
    io::write_file_atomic(staging / run_marker_name, marker_text());
    io::write_file_atomic(staging / "config.toml", config_toml);
    dir.lock_ = RunLock::acquire(staging);  // moves with the directory
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
  if (exists) {
    if (const std::string w = replace_directory(staging, target); !w.empty()) dir.warnings_.push_back(w);
  } else {
    fs::rename(staging, target, ec);  // fails if someone created it meanwhile
    if (ec) {
      std::error_code ignore;
      fs::remove_all(staging, ignore);
      fail(fmt::format("cannot create run directory '{}'", path_in.string()), ec);
    }
  }
  return dir;
}

RunDirectory RunDirectory::open(const fs::path& path) {
  if (!fs::is_directory(path)) throw IoError(fmt::format("run directory '{}' does not exist", path.string()));
  if (!is_run_directory(path))
    throw IoError(fmt::format("'{}' is not a capsflow run directory (it has no config.toml)", path.string()));
  RunDirectory dir(fs::absolute(path).lexically_normal());
  dir.lock_ = RunLock::acquire(dir.path_);
  return dir;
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
