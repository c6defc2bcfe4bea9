#pragma once
// The directory that holds one run: config.toml (the resolved configuration),
// log.txt, summary.json and the outputs of later stages, and the marker
// (.capsflow-run, run_contents.hpp) and lock (.capsflow-lock, run_lock.hpp)
// files. It appears atomically: it is assembled under a hidden temporary name
// and renamed into place, so no half-made run directory is ever seen under its
// real name. The RunDirectory object holds the lock for as long as a copy lives.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "capsflow/io/run_lock.hpp"

namespace capsflow::io {

class RunDirectory {
 public:
  // Creates `path` holding config.toml with `config_toml`, the marker, and the
  // lock (held). An existing path is refused unless `force`; even then only an
  // empty directory or a run directory capsflow made, that no one is writing,
  // holding only capsflow's files and deletable in full, is replaced.
  static RunDirectory create(const std::filesystem::path& path, const std::string& config_toml, bool force);
  // An existing run directory (it must hold config.toml), locked for writing.
  static RunDirectory open(const std::filesystem::path& path);

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path file(const std::string& name) const { return path_ / name; }

  // Writes `name` under a temporary name and renames it, so readers see the
  // old or the new content, never a partial file.
  void write_file_atomic(const std::string& name, const std::string& content) const;

  // What went wrong without stopping the run (a replaced run not deleted in full), for the log.
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  explicit RunDirectory(std::filesystem::path p) : path_(std::move(p)) {}
  std::filesystem::path path_;
  std::shared_ptr<RunLock> lock_;
  std::vector<std::string> warnings_;
};

// runs/<stem>-YYYYmmdd-HHMMSS (UTC): a fresh default name for `capsflow run`.
std::filesystem::path default_run_path(const std::string& stem);

// Writes `content` to `path` through a temporary file and a rename.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);

}  // namespace capsflow::io
