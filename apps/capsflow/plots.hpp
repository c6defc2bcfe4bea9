#pragma once
// The pictures `capsflow run` and `resume` draw at the end: D and theta
// against time from capsules.csv (tools/plot_timeseries.py), into
// RUN/plots/. Needs /usr/bin/python3 with matplotlib and the tools folder (the
// source tree's tools/, or $CAPSFLOW_TOOLS); without them, or when the plot
// fails, the run only logs a warning: a picture never fails a run.
#include <filesystem>

#include "capsflow/io/run_log.hpp"

namespace capsflow::app {

// Draws the plots of a finished (or stopped) capsule run and says on stdout
// where they are; returns whether it drew them.
bool draw_run_plots(const std::filesystem::path& run_dir, io::RunLog& log);

}  // namespace capsflow::app
