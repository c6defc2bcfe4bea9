#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>

#include "capsflow/config/config.hpp"
#include "capsflow/config/loader.hpp"
#include "capsflow/core/build_info.hpp"
#include "capsflow/core/error.hpp"
#include "capsflow/fluid/pure_fluid.hpp"
#include "capsflow/io/progress.hpp"
#include "capsflow/io/json_writer.hpp"
#include "capsflow/io/run_directory.hpp"
#include "capsflow/io/run_log.hpp"
#include "case_plan.hpp"
#include "commands.hpp"

namespace fs = std::filesystem;

namespace capsflow::app {

namespace {

config::ResolvedConfig load(const std::optional<fs::path>& file, const std::vector<std::string>& overrides) {
  return file ? config::load_file(*file, overrides) : config::builtin_default(overrides);
}

int apply_threads(const std::optional<int>& threads) {
  if (threads) omp_set_num_threads(*threads);
  return omp_get_max_threads();
}

io::JsonObject summary(const std::string& status, const config::Config& cfg, int threads, double wall_seconds,
                       std::int64_t steps = 0, double t = 0.0) {
  const auto& b = build_info();
  io::JsonObject j;
  j.set("status", status)
      .set("capsflow_version", b.version)
      .set("git_revision", b.git_revision)
      .set("config_fingerprint", cfg.resolved.fingerprint())
      .set("threads", threads)
      .set("steps", steps)
      .set("t", t)
      .set("wall_seconds", wall_seconds)
      .set("capsules", static_cast<std::int64_t>(cfg.capsules.size()));
  return j;
}

// Time step of a pure-fluid Navier-Stokes run: the given one, or an advective
// limit 0.25 h_min / u_max with u_max = Ly/2 the wall speed (viscous terms
// are implicit, so they set no limit).
double fluid_dt(const config::Config& cfg) {
  if (cfg.time.dt) return *cfg.time.dt;
  double h = 1e300;
  for (int d = 0; d < 3; ++d) h = std::min(h, cfg.domain.size[d] / static_cast<double>(cfg.grid.cells[d]));
  return 0.25 * h / (0.5 * cfg.domain.size[1]);
}

// A case without capsules: the fluid alone; writes fluid.csv row by row.
std::pair<long, double> run_fluid_only(const config::Config& cfg, const io::RunDirectory& dir, io::RunLog& log, int threads) {
  const auto& L = cfg.domain.size;
  const auto& N = cfg.grid.cells;
  fluid::PureFluidCase c{fluid::Grid(static_cast<int>(N[0]), static_cast<int>(N[1]), static_cast<int>(N[2]), L[0], L[1], L[2])};
  c.re = cfg.flow.Re;
  c.dt = fluid_dt(cfg);
  c.t_end = cfg.time.t_end;
  c.initial = cfg.flow.initial == config::InitialFlow::rest ? fluid::InitialFlow::rest : fluid::InitialFlow::shear;
  c.body_force = cfg.flow.body_force;
  c.every = cfg.output.every;
  c.threads = threads;
  c.planning = cfg.solver.fft_planning == config::FftPlanning::measure ? fluid::Planning::measure : fluid::Planning::estimate;
  log.write(c.re > 0 ? fmt::format("pure fluid: Navier-Stokes, Re = {}, dt = {}", c.re, c.dt)
                     : std::string("pure fluid: Stokes flow (one solve)"));
  std::ofstream csv(dir.file("fluid.csv"));
  if (!csv) throw IoError(fmt::format("cannot write '{}'", dir.file("fluid.csv").string()));
  csv << fluid::fluid_csv_header() << '\n' << std::flush;
  io::Progress progress(0.0, c.t_end, 0, std::cerr, io::Progress::Options{io::stderr_is_terminal(), 0.5, 60.0});
  double t_last = 0;
  long rows = 0;
  const long steps = fluid::run_pure_fluid(c, [&](const fluid::FluidDiagnostics& d) {
    csv << fluid::fluid_csv_row(d) << '\n' << std::flush;  // a crash loses at most the current row
    t_last = d.t;
    progress.update(c.re > 0 ? std::lround(d.t / c.dt) : 0, d.t);
    ++rows;
  });
  progress.finish(steps, t_last);
  log.write(fmt::format("pure fluid: {} steps, {} rows of fluid.csv, t = {}", steps, rows, t_last));
  return {steps, t_last};
}

}  // namespace

std::string show_config(const std::optional<fs::path>& file, const std::vector<std::string>& overrides) {
  const auto cfg = config::build(load(file, overrides));  // cross-key checks too
  return cfg.resolved.to_toml();
}

int run_case(const RunOptions& opt) {
  const auto wall_start = std::chrono::steady_clock::now();
  const config::Config cfg = config::build(load(opt.config, opt.overrides));
  // Refuse before creating anything, so no empty run directory is left behind.
  if (!opt.dry_run && !cfg.capsules.empty())
    throw UnsupportedError(
        "this build of capsflow can run the fluid alone (no [[capsule]]) but cannot step capsules yet: the "
        "coupled capsule-fluid time loop is not part of it. Run with --dry-run to validate the case and write its "
        "run directory and plan.");
  const int threads = apply_threads(opt.threads);
  const fs::path out = opt.out ? *opt.out : io::default_run_path(opt.config ? opt.config->stem().string() : "default");
  const auto dir = io::RunDirectory::create(out, cfg.resolved.to_toml(), opt.force);

  io::RunLog log(dir.file("log.txt"), false);
  const auto& b = build_info();
  log.write(fmt::format("capsflow {} (git {}), {}", b.version, b.git_revision, b.compiler));
  log.write("command: " + opt.command_line);
  log.write(fmt::format("config {} (fingerprint {}), {} OpenMP threads", cfg.resolved.source,
                        cfg.resolved.fingerprint(), threads));
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };
  try {
    const CasePlan plan = make_plan(cfg);
    const std::string text = describe(cfg, plan);
    dir.write_file_atomic("plan.txt", text);
    std::cout << text;
    for (const auto& w : plan.warnings) log.write("warning: " + w);
    if (opt.dry_run) {
      log.write(fmt::format("dry run: set-up complete, 0 steps, wall time {:.3f} s", elapsed()));
      dir.write_file_atomic("summary.json", summary("planned", cfg, threads, elapsed()).dump());
    } else {
      const auto [steps, t] = run_fluid_only(cfg, dir, log, threads);
      log.write(fmt::format("finished: {} steps, t = {}, wall time {:.3f} s", steps, t, elapsed()));
      dir.write_file_atomic("summary.json", summary("finished", cfg, threads, elapsed(), steps, t).dump());
    }
    std::cout << fmt::format("run directory {}\n", dir.path().string());
    return 0;
  } catch (const std::exception& e) {
    // Leave a record of the failure in the run directory before reporting it.
    log.write(std::string("failed: ") + e.what());
    dir.write_file_atomic("summary.json", summary("failed", cfg, threads, elapsed()).set("error", e.what()).dump());
    throw;
  }
}

int resume_run(const fs::path& run_dir, const std::vector<std::string>& /*overrides*/) {
  const auto dir = io::RunDirectory::open(run_dir);
  const fs::path ckpt = dir.file("checkpoint");
  std::error_code ec;
  if (!fs::is_directory(ckpt) || fs::is_empty(ckpt, ec))
    throw IoError(fmt::format("'{}' has no checkpoint to resume from ({} is missing or empty); "
                              "this build of capsflow does not write checkpoints yet",
                              run_dir.string(), ckpt.string()));
  throw UnsupportedError("this build of capsflow cannot read checkpoints yet");
}

}  // namespace capsflow::app
