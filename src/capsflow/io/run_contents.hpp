#pragma once
// What `--force` may delete: a run directory is recognised by the marker file
// capsflow writes into every run directory it creates (.capsflow-run), and in
// it only the names capsflow writes are its own. Everything else (a user's
// notes, a source tree that happened to hold a config.toml) is foreign, and a
// directory with foreign files is never replaced.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace capsflow::io {

inline constexpr const char* run_marker_name = ".capsflow-run";

bool has_run_marker(const std::filesystem::path& dir);

// The entries of `run` (relative paths, sorted) that capsflow does not write.
std::vector<std::string> foreign_entries(const std::filesystem::path& run);

// A directory of the tree under `run` (or `run` itself) whose entries this
// process cannot delete, if there is one: replacing the run would fail half way.
std::optional<std::filesystem::path> undeletable_directory(const std::filesystem::path& run);

}  // namespace capsflow::io
