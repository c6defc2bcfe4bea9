#pragma once
// `capsflow sweep SWEEP.toml`: the full grid of a few configuration keys,
// each case a run of the base configuration with --set overrides, at most
// `jobs` at once, resumable, with one summary table ROOT/sweep.csv.
// File format and table columns: docs/campaigns.md.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "campaign_file.hpp"
#include "case_runner.hpp"

namespace capsflow::app {

struct SweepParameter {
  std::string key;                  // as --set takes it, e.g. capsule.0.viscosity_ratio
  std::vector<std::string> values;  // --set values (TOML literals)
  std::vector<std::string> labels;  // the same as plain text (names, CSV)
};

struct SweepFile {
  CampaignCommon common;
  std::vector<SweepParameter> parameters;  // sorted by key (TOML tables are unordered); the grid is their product
};

struct SweepCase {
  CaseSpec spec;
  std::vector<std::string> labels;  // one per parameter
};

// Reads and validates a sweep file; every problem at once (ConfigError).
// `out`: replaces the file's output root when given.
SweepFile read_sweep_file(const std::filesystem::path& file, const std::optional<std::filesystem::path>& out = std::nullopt);

// The grid: the last parameter varies fastest. Each case's configuration is
// validated (ConfigError naming the case) and fingerprinted.
std::vector<SweepCase> sweep_cases(const SweepFile& sweep);

// ROOT/sweep.csv text: one row per case, read from each run's summary.json
// (`outcomes`: what happened to the cases in this invocation, by name).
std::string sweep_table(const SweepFile& sweep, const std::vector<SweepCase>& cases,
                        const std::vector<CaseOutcome>& outcomes);

struct SweepOptions {
  std::filesystem::path file;
  std::optional<std::filesystem::path> out;
  std::optional<int> jobs;  // replace the file's jobs
  bool dry_run = false;     // list the cases, run nothing
};

// Exit code: 0 when every case finished, else that of the first failure.
int run_sweep(const SweepOptions& options);

// A CSV cell, quoted when it holds a comma, a quote or a newline.
std::string csv_cell(const std::string& text);

}  // namespace capsflow::app
