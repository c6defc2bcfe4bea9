#pragma once
// The directory that holds one run: config.toml (the resolved configuration),
// log.txt, summary.json and the outputs of later stages. It appears
// atomically: it is assembled under a hidden temporary name and renamed into
// place, so no half-made run directory is ever seen under its real name.
#include <filesystem>
#include <string>

namespace capsflow::io {

class RunDirectory {
 public:
  // Creates `path` holding config.toml with `config_toml`. An existing path is
  // refused unless `force`; even then only a previous run directory (one that
  // holds config.toml) or an empty directory is replaced, never anything else.
  static RunDirectory create(const std::filesystem::path& path, const std::string& config_toml, bool force);
  // An existing run directory (it must hold config.toml).
  static RunDirectory open(const std::filesystem::path& path);

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path file(const std::string& name) const { return path_ / name; }

  // Writes `name` under a temporary name and renames it, so readers see the
  // old or the new content, never a partial file.
  void write_file_atomic(const std::string& name, const std::string& content) const;

 private:
  explicit RunDirectory(std::filesystem::path p) : path_(std::move(p)) {}
  std::filesystem::path path_;
};

// runs/<stem>-YYYYmmdd-HHMMSS (UTC): a fresh default name for `capsflow run`.
std::filesystem::path default_run_path(const std::string& stem);

// Writes `content` to `path` through a temporary file and a rename.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);

}  // namespace capsflow::io
