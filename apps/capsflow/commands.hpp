#pragma once
// The subcommands of the capsflow command line, callable in-process.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace capsflow::app {

struct RunOptions {
  std::optional<std::filesystem::path> config;  // none: the built-in default case
  std::optional<std::filesystem::path> out;     // none: runs/<stem>-<UTC time>
  std::vector<std::string> overrides;           // --set key.path=value
  std::optional<int> threads;                   // none: OpenMP's default
  bool force = false;                           // replace an existing run directory
  bool dry_run = false;                         // set up and report, do not step
  bool plots = true;                            // draw RUN/plots/ at the end (plots.hpp)
  std::optional<std::filesystem::path> from;    // --from: a checkpoint file or a run directory to branch from
  std::string command_line;                     // for log.txt
};

int run_case(const RunOptions& options);
int resume_run(const std::filesystem::path& run_dir, const std::vector<std::string>& overrides,
               std::optional<int> threads = std::nullopt, bool plots = true);
std::string info_text();
// Resolved configuration (file or built-in default) as TOML, after validation.
std::string show_config(const std::optional<std::filesystem::path>& config, const std::vector<std::string>& overrides);

// The whole command line: parses argv, runs the subcommand, turns errors into
// a message on stderr and the exit code of their category.
int main_cli(int argc, const char* const* argv);

}  // namespace capsflow::app
