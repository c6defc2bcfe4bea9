#include "capsflow/io/run_contents.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>

#include "capsflow/io/run_lock.hpp"

namespace fs = std::filesystem;

namespace capsflow::io {

namespace {

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A temporary file of an atomic write or of an HDF5 file that a killed run left.
bool temporary(const std::string& name) { return name.find(".tmp-") != std::string::npos; }

bool own_top_level_file(const std::string& name) {
  static const std::array<const char*, 11> names{"config.toml",   "log.txt",       "summary.json", "plan.txt",
                                                 "capsules.csv",  "fluid.csv",     "contacts.csv", "capsules.xdmf",
                                                 "fields.xdmf",   run_marker_name, run_lock_name};
  return std::find_if(names.begin(), names.end(), [&](const char* n) { return name == n; }) != names.end() ||
         (name.front() == '.' && temporary(name));
}

// The files capsflow and its tools write into each subdirectory of a run.
bool own_file_in(const std::string& folder, const std::string& name) {
  if (folder == "checkpoint" || folder == "capsules" || folder == "fields")
    return starts_with(name, "step_") && (ends_with(name, ".h5") || temporary(name));
  if (folder == "plots")
    return ends_with(name, ".png") || ends_with(name, ".pdf") || ends_with(name, ".svg") || name == "plot_log.txt";
  if (folder == "analysis") return name == "diffusion.csv" || name == "diffusion.json" || temporary(name);
  return false;
}

bool own_folder(const std::string& name) {
  return name == "checkpoint" || name == "capsules" || name == "fields" || name == "plots" || name == "analysis";
}

}  // namespace

bool has_run_marker(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / run_marker_name, ec);
}

std::vector<std::string> foreign_entries(const fs::path& run) {
  std::vector<std::string> foreign;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(run, ec)) {
    const std::string name = e.path().filename().string();
    if (e.is_directory(ec) && !e.is_symlink(ec) && own_folder(name)) {
      for (const auto& f : fs::directory_iterator(e.path(), ec))
        if (!f.is_regular_file(ec) || f.is_symlink(ec) || !own_file_in(name, f.path().filename().string()))
          foreign.push_back(name + "/" + f.path().filename().string());
    } else if (!e.is_regular_file(ec) || e.is_symlink(ec) || !own_top_level_file(name)) {
      foreign.push_back(name);
    }
  }
  std::sort(foreign.begin(), foreign.end());
  return foreign;
}

std::optional<fs::path> undeletable_directory(const fs::path& run) {
  const auto writable = [](const fs::path& d) { return ::access(d.c_str(), W_OK | X_OK) == 0; };
  if (!writable(run)) return run;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(run, ec))
    if (e.is_directory(ec) && !e.is_symlink(ec) && !writable(e.path())) return e.path();
  return std::nullopt;
}

}  // namespace capsflow::io
