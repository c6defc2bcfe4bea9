#include <fmt/format.h>
#include <fmt/ranges.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <vector>

#include "capsflow/config/config.hpp"
#include "capsflow/config/loader.hpp"
#include "capsflow/config/value.hpp"
#include "capsflow/core/build_info.hpp"
#include "capsflow/core/error.hpp"
#include "capsflow/fluid/pure_fluid.hpp"
#include "capsflow/io/checkpoint.hpp"
#include "capsflow/driver/run_loop.hpp"
#include "capsflow/sim/marker_phase.hpp"
#include "capsflow/sim/simulation.hpp"
#include "capsflow/io/appended_file.hpp"
#include "capsflow/io/progress.hpp"
#include "capsflow/io/json_writer.hpp"
#include "capsflow/io/run_directory.hpp"
#include "capsflow/io/run_log.hpp"
#include "case_plan.hpp"
#include "memory_check.hpp"
#include "plots.hpp"
#include "post_analysis.hpp"
#include "signals.hpp"
#include "commands.hpp"
#include "launcher.hpp"
#include "wait_policy.hpp"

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
// limit 0.25 h_min / u_max with u_max the base flow's largest speed (Ly/2 in
// shear; viscous terms are implicit, so they set no limit).
double fluid_dt(const config::Config& cfg) {
  if (cfg.time.dt) return *cfg.time.dt;
  const double u_max = sim::base_flow(cfg).max_speed(cfg.domain.size[1]);
  return u_max > 0 ? 0.25 * cfg.smallest_spacing() / u_max : cfg.time.t_end;  // walls at rest, no drive: one step
}

// A case without capsules: the fluid alone; writes fluid.csv row by row.
std::pair<long, double> run_fluid_only(const config::Config& cfg, const io::RunDirectory& dir, io::RunLog& log, int threads) {
  const auto& L = cfg.domain.size;
  const auto& N = cfg.grid.cells;
  fluid::PureFluidCase c{fluid::Grid(static_cast<int>(N[0]), static_cast<int>(N[1]), static_cast<int>(N[2]), L[0], L[1], L[2])};
  c.re = cfg.flow.Re;
  c.dt = fluid_dt(cfg);
  if (c.re > 0) c.implicitness = sim::viscous_implicitness(cfg, c.dt);
  c.t_end = cfg.time.t_end;
  c.initial = cfg.flow.initial == config::InitialFlow::rest ? fluid::InitialFlow::rest : fluid::InitialFlow::laminar;
  c.base = sim::base_flow(cfg);
  c.hold_flow_rate = cfg.flow.drive == config::DriveChoice::flow_rate;
  c.body_force = cfg.flow.body_force;
  c.every = cfg.output.every;
  c.threads = threads;
  c.planning = cfg.solver.fft_planning == config::FftPlanning::measure ? fluid::Planning::measure : fluid::Planning::estimate;
  log.write("base flow: " + c.base.describe(cfg.domain.size[1]));
  log.write(c.re > 0 ? fmt::format("pure fluid: Navier-Stokes, Re = {}, dt = {}, viscous terms {}", c.re, c.dt,
                                    c.implicitness == 1.0 ? "backward Euler" : "Crank-Nicolson")
                     : std::string("pure fluid: Stokes flow (one solve)"));
  io::AppendedFile csv(dir.file("fluid.csv"), false);
  csv << fluid::fluid_csv_header() << "\n";
  csv.flush();
  io::Progress progress(0.0, c.t_end, 0, std::cerr, io::Progress::Options{io::stderr_is_terminal(), 0.5, 60.0});
  double t_last = 0;
  long rows = 0;
  const long steps = fluid::run_pure_fluid(c, [&](const fluid::FluidDiagnostics& d) {
    csv << fluid::fluid_csv_row(d) << "\n";
    csv.flush();  // a crash loses at most the current row
    t_last = d.t;
    progress.update(c.re > 0 ? std::lround(d.t / c.dt) : 0, d.t);
    ++rows;
  });
  progress.finish(steps, t_last);
  log.write(fmt::format("pure fluid: {} steps, {} rows of fluid.csv, t = {}", steps, rows, t_last));
  return {steps, t_last};
}

struct CapsuleRunResult {
  long steps = 0;
  double t = 0;
  std::vector<io::JsonObject> capsules;  // last diagnostics per capsule
  long checkpoint_step = -1;             // the newest good checkpoint, -1: none yet
};

std::vector<io::JsonObject> capsule_summaries(const sim::Simulation& s, const std::vector<sim::CapsuleRow>& rows) {
  std::vector<io::JsonObject> out;
  for (std::size_t c = 0; c < rows.size(); ++c) {
    const auto& sh = rows[c].shape;
    io::JsonObject j;
    j.set("D", sh.D).set("theta", sh.theta).set("centroid", std::vector<double>{sh.centroid.x, sh.centroid.y, sh.centroid.z})
        .set("volume_change", sh.volume / s.initial_volumes()[c] - 1.0);
    out.push_back(j);
  }
  return out;
}

// summary.json of a capsule run: the top-level fields, the last diagnostics
// per capsule, and the analyses of the whole time series (post_analysis.hpp).
void write_capsule_summary(const io::RunDirectory& dir, const config::Config& cfg, io::JsonObject j,
                           std::vector<io::JsonObject> capsules) {
  add_run_analyses(dir.path(), cfg, capsules, j);
  if (!capsules.empty()) j.set("capsules", capsules);
  dir.write_file_atomic("summary.json", j.dump());
}

// The coupled time loop (driver/run_loop.hpp) with the observers of a capsule run, from the
// simulation's current state to its last step. `resumed`: continue the run directory's files
// from the checkpoint the state came from. Returns 0, or the signal (signals.hpp) that stopped
// it early after a checkpoint of the step it had reached; `last` follows the loop's record.
// On MPI ranks: how the case is split (log.txt), and at the end what the communication cost.
void log_ranks(io::RunLog& log, const sim::Simulation& s, int threads) {
  const sim::SlabCoupling* slab = s.slab();
  if (slab == nullptr) return;
  const fluid::Slab& p = slab->slab();
  // Each capsule's work is its centroid's rank's (sim/capsule_owners.hpp): the split at the start.
  std::vector<int> owned(static_cast<std::size_t>(p.ranks), 0);
  for (const auto& c : s.capsules()) ++owned[static_cast<std::size_t>(s.owners().owner_of_height(sim::mean_point(c.x).y))];
  log.write(fmt::format("MPI: {} ranks x {} OpenMP threads; the fluid in slabs of {} y-levels and {} x-z Fourier modes "
                        "per rank (the last ranks fewer) (sim/slab_coupling.hpp); each capsule's forces, contact and "
                        "corrections by the rank of its centroid's level, now {} capsules per rank (sim/capsule_owners.hpp)",
                        p.ranks, threads, p.level_block, p.mode_block, fmt::join(owned, "/")));
}

void log_communication(io::RunLog& log, const sim::Simulation& s, double wall_seconds) {
  const sim::SlabCoupling* slab = s.slab();
  if (slab == nullptr || wall_seconds <= 0) return;
  log.write(fmt::format("MPI communication on rank 0: {:.3f} s of {:.3f} s ({:.1f} %: the fluid's all-to-alls and halo "
                        "faces, the velocity's halos and the markers' reduction, waiting for the other ranks included)",
                        slab->communication_seconds(), wall_seconds, 100.0 * slab->communication_seconds() / wall_seconds));
}

int run_capsules(const config::Config& cfg, const io::RunDirectory& dir, io::RunLog& log, sim::Simulation& s,
                 bool resumed, CapsuleRunResult& last) {
  const std::optional<driver::Continuation> from =
      resumed ? std::optional<driver::Continuation>(driver::continuation_of(s, cfg.output.every)) : std::nullopt;
  driver::RunLoop::Options options;
  options.stop_requested = [] { return StopSignals::requested(); };
  driver::RunLoop loop(cfg, dir.path(), log, s, from, options);
  driver::add_run_observers(loop, cfg, dir.path(), log, s, from);
  const auto follow = [&] {
    const auto& r = loop.record();
    last.steps = r.steps;
    last.t = r.t;
    last.checkpoint_step = r.checkpoint_step;
    if (!r.rows.empty()) last.capsules = capsule_summaries(s, r.rows);
  };
  try {
    const int stopped = loop.run(s);
    follow();
    return stopped;
  } catch (...) {
    follow();
    throw;
  }
}

// A run stopped by a signal: log it, summary.json with status "stopped", and
// how to continue. Returns the exit code (signals.hpp).
int report_stopped(int signal, const io::RunDirectory& dir, const config::Config& cfg, io::RunLog& log, io::JsonObject j,
                   const CapsuleRunResult& last) {
  const std::string how = fmt::format("capsflow resume {}", dir.path().string());
  log.write(fmt::format("stopped by {} at step {} (t = {}) after a checkpoint; continue with: {}", StopSignals::name(signal),
                        last.steps, last.t, how));
  write_capsule_summary(dir, cfg, j.set("signal", std::string(StopSignals::name(signal))), last.capsules);
  std::cout << fmt::format("stopped by {} at step {} (t = {}), checkpoint written; continue with:\n  {}\n",
                           StopSignals::name(signal), last.steps, last.t, how);
  return StopSignals::exit_code(signal);
}

// A write that failed stops the run; the message says what the run
// directory still holds and how to go on from it.
WriteError stopped_by_write(const WriteError& e, const io::RunDirectory& dir, const CapsuleRunResult& last) {
  const std::string state =
      last.checkpoint_step < 0
          ? "no checkpoint was written yet: free space and run the case again"
          : fmt::format("the run directory keeps its last good checkpoint (step {}): free space, then continue with "
                        "`capsflow resume {}`",
                        last.checkpoint_step, dir.path().string());
  const std::string what = e.what(), prefix = "cannot write '" + e.file() + "': ";
  return WriteError(e.file(), what.substr(what.rfind(prefix, 0) == 0 ? prefix.size() : 0) + "; the run stopped; " + state);
}

// A failed run leaves its record (log.txt, summary.json "failed") if the disk
// still takes it; a failure while writing that record is only reported, so
// that the run ends with the first error.
void record_failure(const io::RunDirectory& dir, const config::Config& cfg, io::RunLog& log, io::JsonObject j,
                    const CapsuleRunResult& last, const std::string& error) {
  try {
    log.write("failed: " + error);
    j.set("error", error);
    if (cfg.capsules.empty()) dir.write_file_atomic("summary.json", j.dump());
    else write_capsule_summary(dir, cfg, j, last.capsules);
  } catch (const Error& also) {
    std::cerr << "capsflow: could not record the failure in " << dir.path().string() << ": " << also.what() << '\n';
  }
}

// Records a failure of run or resume and rethrows it (a write failure with
// what the directory keeps). Call from a catch block.
[[noreturn]] void fail_run(const io::RunDirectory& dir, const config::Config& cfg, io::RunLog& log, io::JsonObject j,
                           const CapsuleRunResult& last) {
  try {
    throw;
  } catch (const WriteError& e) {
    const WriteError stopped = cfg.capsules.empty() ? e : stopped_by_write(e, dir, last);
    record_failure(dir, cfg, log, j, last, stopped.what());
    throw stopped;
  } catch (const std::exception& e) {
    record_failure(dir, cfg, log, j, last, e.what());
    throw;
  }
}

// A resumed run keeps its time step (bitwise continuation), so it can end
// exactly at time.t_end only if that is a whole number of steps, and not
// before the checkpoint. Anything else is refused, saying what would do.
void check_resumed_end(double t_end, const io::Checkpoint& ck, double dt) {
  if (t_end < ck.t)
    throw ConfigError(fmt::format("--set time.t_end={}: the checkpoint is at t = {} (step {}); a resumed run cannot end "
                                  "before it. Give time.t_end >= {}",
                                  config::format_real(t_end), config::format_real(ck.t), ck.step, config::format_real(ck.t)));
  const double steps = t_end / dt;
  if (std::abs(steps - std::round(steps)) > 1e-9 * std::max(1.0, steps)) {
    const double below = std::floor(steps) * dt, above = std::ceil(steps) * dt;
    throw ConfigError(fmt::format("--set time.t_end={}: not a whole number of this run's time steps (dt = {}), so the run "
                                  "could not end exactly there; the nearest ends are time.t_end={:.10g} and time.t_end={:.10g}",
                                  config::format_real(t_end), config::format_real(dt), below, above));
  }
}

// The state a branch starts from (`capsflow run --from`): a checkpoint
// file, or a run directory's newest intact checkpoint.
io::CheckpointRead branch_checkpoint(const fs::path& from) {
  std::error_code ec;
  if (fs::is_directory(from, ec)) return io::read_latest_checkpoint(from);
  if (!fs::is_regular_file(from, ec))
    throw IoError(fmt::format("--from {}: no such checkpoint file or run directory", from.string()));
  io::CheckpointRead r;
  try {
    r.checkpoint = io::read_checkpoint(from);
  } catch (const Error& e) {
    throw IoError(fmt::format("--from {}: {}", from.string(), e.what()));
  }
  r.file = from;
  return r;
}

// A branch is a new run: --out must not be the run it starts from (with
// --force that would delete the checkpoints it came from).
void refuse_branch_into_itself(const fs::path& from, const fs::path& out) {
  std::error_code ec;
  const fs::path source = fs::is_directory(from, ec) ? from : from.parent_path().parent_path();
  if (fs::exists(out, ec) && fs::equivalent(source, out, ec))
    throw ConfigError(fmt::format("--out {} is the run --from {} starts from; a branch is a new run directory: name "
                                  "another with --out",
                                  out.string(), from.string()));
}

// A branch: the simulation of this configuration started from another run's
// checkpoint, fitted (Simulation::start_from) before the run directory exists,
// so a checkpoint that does not fit creates nothing.
std::unique_ptr<sim::Simulation> branch_of(const config::Config& cfg, int threads, const fs::path& from,
                                           std::string& described) {
  if (cfg.capsules.empty())
    throw UnsupportedError("--from: a case without capsules has no state worth branching from (it is one solve)");
  const io::CheckpointRead ck = branch_checkpoint(from);
  auto s = std::make_unique<sim::Simulation>(cfg, threads);
  s->start_from(ck.checkpoint, ck.file.string());
  const double dt_then = ck.checkpoint.array("simulation").at(0);
  described = fmt::format("branched from {} (step {}, t = {}, time step {:.6g}{})", ck.file.string(), ck.checkpoint.step,
                          config::format_real(ck.checkpoint.t), dt_then,
                          dt_then == s->dt() ? ", kept: the exact continuation of its state"
                                             : fmt::format(", now {:.6g}: the first step is Euler", s->dt()));
  return s;
}

}  // namespace

std::string show_config(const std::optional<fs::path>& file, const std::vector<std::string>& overrides) {
  const auto cfg = config::build(load(file, overrides));  // cross-key checks too
  return cfg.resolved.to_toml();
}

int run_case(const RunOptions& opt) {
  const auto wall_start = std::chrono::steady_clock::now();
  const config::Config cfg = config::build(load(opt.config, opt.overrides));  // config errors: before anything is created
  if (!opt.dry_run) check_memory(cfg, machine_share());  // (a dry run reports it in the plan)
  const int threads = apply_threads(opt.threads);
  std::string branched;
  if (run_communicator() != MPI_COMM_NULL && opt.from)
    throw UnsupportedError("--from on MPI ranks: a branch of a run is not yet supported there; run it on one rank");
  if (run_communicator() != MPI_COMM_NULL && cfg.capsules.empty())
    throw UnsupportedError("a run without capsules on MPI ranks is not yet supported; run it on one rank");
  if (run_communicator() != MPI_COMM_NULL) sim::SlabCoupling::check_supported(cfg, run_communicator());  // before the run directory
  std::unique_ptr<sim::Simulation> branch = opt.from ? branch_of(cfg, threads, *opt.from, branched) : nullptr;
  const fs::path out = opt.out ? *opt.out : io::default_run_path(opt.config ? opt.config->stem().string() : "default");
  if (opt.from) refuse_branch_into_itself(*opt.from, out);
  const auto dir = io::RunDirectory::create(out, cfg.resolved.to_toml(), opt.force);

  io::RunLog log(dir.file("log.txt"), false);
  const auto& b = build_info();
  log.write(fmt::format("capsflow {} (git {}), {}", b.version, b.git_revision, b.compiler));
  log.write("command: " + opt.command_line);
  log.write(fmt::format("config {} (fingerprint {}), {} OpenMP threads, waiting {}", cfg.resolved.source,
                        cfg.resolved.fingerprint(), threads, wait_policy_in_effect()));
  for (const auto& w : dir.warnings()) log.write("warning: " + w);
  if (branch) log.write(branched);
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };
  CapsuleRunResult last;  // the last output of a capsule run, kept for a failure summary
  long failed_steps = 0;
  try {
    const CasePlan plan = make_plan(cfg);
    const std::string text = describe(cfg, plan);
    dir.write_file_atomic("plan.txt", text);
    std::cout << text;
    for (const auto& w : plan.warnings) log.write("warning: " + w);
    if (opt.dry_run) {
      log.write(fmt::format("dry run: set-up complete, 0 steps, wall time {:.3f} s", elapsed()));
      dir.write_file_atomic("summary.json", summary("planned", cfg, threads, elapsed()).dump());
    } else if (cfg.capsules.empty()) {
      const auto [steps, t] = run_fluid_only(cfg, dir, log, threads);
      log.write(fmt::format("finished: {} steps, t = {}, wall time {:.3f} s", steps, t, elapsed()));
      dir.write_file_atomic("summary.json", summary("finished", cfg, threads, elapsed(), steps, t).dump());
    } else {
      int stopped = 0;
      try {
        if (!branch) branch = std::make_unique<sim::Simulation>(cfg, threads, std::nullopt, run_communicator(), sim::RankRole::leader);
        log_ranks(log, *branch, threads);
        const StopSignals stop_signals;  // Ctrl-C or kill: checkpoint and stop (during set-up: end at once)
        stopped = run_capsules(cfg, dir, log, *branch, false, last);
      } catch (const std::exception&) {
        failed_steps = last.steps;
        throw;
      }
      if (stopped != 0) {
        const int code = report_stopped(stopped, dir, cfg, log, summary("stopped", cfg, threads, elapsed(), last.steps, last.t), last);
        if (opt.plots) draw_run_plots(dir.path(), log);
        return code;
      }
      log_communication(log, *branch, elapsed());
      log.write(fmt::format("finished: {} steps, t = {}, wall time {:.3f} s", last.steps, last.t, elapsed()));
      write_capsule_summary(dir, cfg, summary("finished", cfg, threads, elapsed(), last.steps, last.t), last.capsules);
      if (opt.plots) draw_run_plots(dir.path(), log);
    }
    std::cout << fmt::format("run directory {}\n", dir.path().string());
    return 0;
  } catch (const std::exception&) {
    fail_run(dir, cfg, log, summary("failed", cfg, threads, elapsed(), failed_steps, last.t), last);
  }
}

int resume_run(const fs::path& run_dir, const std::vector<std::string>& overrides, std::optional<int> threads_opt, bool plots) {
  const auto wall_start = std::chrono::steady_clock::now();
  const auto dir = io::RunDirectory::open(run_dir);
  for (const auto& o : overrides)
    if (o.rfind("time.t_end=", 0) != 0)
      throw ConfigError(fmt::format("--set {}: only time.t_end can change when resuming (to extend the run)", o));
  const config::Config cfg = config::build(config::load_file(dir.file("config.toml"), overrides));
  // The header and whole arrays first (the time step, the fingerprint): the fields are read after
  // the Simulation is built, on slabs by each rank its own levels (Simulation::restore_latest).
  io::CheckpointRead ck = io::read_latest_checkpoint_header(dir.path());
  // A run directory of an earlier capsflow lacks the keys added since: its checkpoint carries the
  // fingerprint of the values its config.toml gives, and the new keys take their defaults.
  const bool earlier = ck.checkpoint.fingerprint != cfg.resolved.continuation_fingerprint() &&
                       ck.checkpoint.fingerprint == cfg.resolved.continuation_fingerprint_of_given();
  if (ck.checkpoint.fingerprint != cfg.resolved.continuation_fingerprint() && !earlier)
    throw ConfigError(fmt::format("checkpoint {} was written by another configuration than {} (fingerprints {} and {}); "
                                  "it cannot be resumed under this one",
                                  ck.file.string(), dir.file("config.toml").string(), ck.checkpoint.fingerprint,
                                  cfg.resolved.continuation_fingerprint()));
  if (cfg.capsules.empty()) throw UnsupportedError("resuming a fluid-only run is not supported (it is one solve, or cheap to redo)");
  if (run_communicator() != MPI_COMM_NULL) sim::SlabCoupling::check_supported(cfg, run_communicator());
  const double dt = ck.checkpoint.array("simulation").at(0);
  check_resumed_end(cfg.time.t_end, ck.checkpoint, dt);
  const int threads = apply_threads(threads_opt);
  io::RunLog log(dir.file("log.txt"), false);
  log.write(fmt::format("resume from {} (step {}, t = {}), {} OpenMP threads, waiting {}", ck.file.filename().string(),
                        ck.checkpoint.step, ck.checkpoint.t, threads, wait_policy_in_effect()));
  for (const auto& skipped : ck.skipped) log.write("skipped damaged checkpoint: " + skipped);
  if (earlier) {
    std::string keys;
    for (const auto& k : cfg.resolved.defaulted_keys()) keys += (keys.empty() ? "" : ", ") + k;
    log.write("the run was started by an earlier capsflow; keys added since take their defaults: " + keys);
  }
  if (!overrides.empty()) io::write_file_atomic(dir.file("config.toml"), cfg.resolved.to_toml());
  const std::string fingerprint = ck.checkpoint.fingerprint;
  ck.checkpoint = io::Checkpoint{};  // (a format 1 file's header read holds its whole fields: not kept)
  sim::Simulation s(cfg, threads, dt, run_communicator(), sim::RankRole::leader);
  log_ranks(log, s, threads);
  const io::CheckpointRead restored = s.restore_latest(dir.path());
  if (restored.file != ck.file) {  // its header read, its fields did not
    if (restored.checkpoint.fingerprint != fingerprint)
      throw ConfigError(fmt::format("checkpoint {} was written by another configuration than {} (fingerprints {} and {})",
                                    restored.file.string(), ck.file.string(), restored.checkpoint.fingerprint, fingerprint));
    for (const auto& skipped : restored.skipped) log.write("skipped damaged checkpoint: " + skipped);
    log.write(fmt::format("resumed from {} instead (step {}, t = {})", restored.file.filename().string(), s.steps(), s.time()));
  }
  const long resumed_step = s.steps();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count(); };
  CapsuleRunResult last;
  last.steps = s.steps();
  last.t = s.time();
  last.checkpoint_step = resumed_step;
  int stopped = 0;
  try {
    const StopSignals stop_signals;
    stopped = run_capsules(cfg, dir, log, s, true, last);
  } catch (const std::exception&) {
    fail_run(dir, cfg, log, summary("failed", cfg, threads, elapsed(), last.steps, last.t), last);
  }
  if (stopped != 0) {
    const int code = report_stopped(stopped, dir, cfg, log, summary("stopped", cfg, threads, elapsed(), s.steps(), s.time()), last);
    if (plots) draw_run_plots(dir.path(), log);
    return code;
  }
  log_communication(log, s, elapsed());
  log.write(fmt::format("finished: {} steps, t = {}, wall time of this part {:.3f} s", s.steps(), s.time(), elapsed()));
  write_capsule_summary(dir, cfg, summary("finished", cfg, threads, elapsed(), s.steps(), s.time()), last.capsules);
  if (plots) draw_run_plots(dir.path(), log);
  std::cout << fmt::format("run directory {} (t = {})\n", dir.path().string(), s.time());
  return 0;
}

}  // namespace capsflow::app
