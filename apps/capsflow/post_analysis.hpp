#pragma once
// Analyses of a whole run from its time series (RUN/capsules.csv), added to
// summary.json at the end of every run and of every resumed part, whether it
// finished, was stopped or failed: they read the file, so a resumed run is
// analysed over its whole history, not only over the part just done.
#include <filesystem>
#include <vector>

#include "capsflow/config/config.hpp"
#include "capsflow/io/json_writer.hpp"

namespace capsflow::app {

// `capsules`: the per-capsule objects of summary.json (last D, theta, ...),
// extended in place; `summary`: the top-level object, extended in place.
// A missing or unreadable capsules.csv adds nothing (a run that failed
// before its first row); an analysis that cannot decide says so in its own
// fields rather than throwing.
void add_run_analyses(const std::filesystem::path& run_dir, const config::Config& cfg,
                      std::vector<io::JsonObject>& capsules, io::JsonObject& summary);

}  // namespace capsflow::app
