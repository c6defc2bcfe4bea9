#include "plots.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <iostream>

namespace fs = std::filesystem;

namespace capsflow::app {

namespace {

const fs::path python = "/usr/bin/python3";  // Debian's, with numpy, matplotlib and h5py

fs::path tools_dir() {
  if (const char* env = std::getenv("CAPSFLOW_TOOLS"); env != nullptr && *env != '\0') return env;
  return CAPSFLOW_TOOLS_DIR;
}

// A path as one shell word.
std::string quoted(const fs::path& p) {
  std::string s = "'";
  for (const char c : p.string()) s += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return s + "'";
}

}  // namespace

bool draw_run_plots(const fs::path& run_dir, io::RunLog& log) {
  const fs::path script = tools_dir() / "plot_timeseries.py";
  std::error_code ec;
  if (!fs::exists(python, ec) || !fs::exists(script, ec)) {
    log.write(fmt::format("plots: skipped ({} not found)", fs::exists(python, ec) ? script.string() : python.string()));
    return false;
  }
  fs::create_directories(run_dir / "plots", ec);
  const fs::path png = run_dir / "plots" / "timeseries.png", plot_log = run_dir / "plots" / "plot_log.txt";
  const std::string command = fmt::format("{} {} {} --out {} > {} 2>&1", quoted(python), quoted(script),
                                          quoted(run_dir / "capsules.csv"), quoted(png), quoted(plot_log));
  const int status = std::system(command.c_str());
  if (status != 0 || !fs::exists(png, ec)) {
    log.write(fmt::format("warning: plots: {} failed (status {}); see {}", script.filename().string(), status, plot_log.string()));
    return false;
  }
  log.write("plots: " + png.string());
  std::cout << fmt::format("plots in {}\n", (run_dir / "plots").string());
  return true;
}

}  // namespace capsflow::app
