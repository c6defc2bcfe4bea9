#pragma once
// `capsflow analyze RUN_DIR`: the hydrodynamic diffusion of a suspension run
// (analysis/diffusion.hpp) from RUN/capsules.csv, written to
// RUN/analysis/diffusion.csv and RUN/analysis/diffusion.json.
#include <filesystem>
#include <optional>
#include <string>
#include <utility>

#include "capsflow/analysis/diffusion.hpp"

namespace capsflow::app {

struct AnalyzeOptions {
  std::filesystem::path run_dir;
  double reference_time = 10;                       // [1/shear rate], the paper's
  std::optional<std::pair<double, double>> window;  // lag window of the fits; none: the paper's [100, 1000]
  int bootstrap = 1000;
};

// Centroid trajectories from a capsules.csv (columns found by name: t,
// capsule, cx, cy, cz); a last output time with fewer rows than capsules
// (a run stopped while writing) is dropped. IoError if unreadable.
analysis::Trajectories read_trajectories(const std::filesystem::path& capsules_csv);

// Runs the analysis, writes the two files, returns the text it prints.
std::string analyze_run(const AnalyzeOptions& options);

}  // namespace capsflow::app
