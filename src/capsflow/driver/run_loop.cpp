#include "capsflow/driver/run_loop.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <iostream>

#include "capsflow/core/error.hpp"
#include "capsflow/io/progress.hpp"
#include "capsflow/driver/contact_output.hpp"
#include "capsflow/driver/image_watch.hpp"
#include "capsflow/driver/quality_watch.hpp"
#include "capsflow/driver/snapshots.hpp"
#include "capsflow/driver/time_series.hpp"

namespace capsflow::driver {

Continuation continuation_of(const sim::Simulation& s, std::int64_t output_every) {
  return Continuation{static_cast<long>(s.steps()), s.time(), s.steps() % output_every == 0};
}

RunLoop::RunLoop(const config::Config& cfg, const std::filesystem::path& run_dir, io::RunLog& log, const sim::Simulation& s,
                 const std::optional<Continuation>& resumed, Options options)
    : cfg_(cfg),
      dir_(run_dir),
      log_(log),
      resumed_(resumed.has_value()),
      options_(std::move(options)),
      fingerprint_(cfg.resolved.continuation_fingerprint()) {
  record_.steps = s.steps();
  record_.t = s.time();
  if (resumed) record_.checkpoint_step = resumed->step;
  describe(s);  // first: the observers added next log their own set-up after it
}

// The set-up the log keeps: the base flow, the time step and its limits, the contact and the
// corrections.
void RunLoop::describe(const sim::Simulation& s) {
  const auto& e = s.estimate();
  log_.write("base flow: " + s.base().describe(cfg_.domain.size[1]));
  log_.write(fmt::format("time step {:.6g} ({} steps); estimate {:.6g} = min(elastic {:.3g}, bending {:.3g}, advective {:.3g}, repulsion {:.3g}), dx = {:.4g}",
                         s.dt(), s.total_steps(), e.dt, e.elastic, e.bending, e.advective, e.repulsion, e.dx));
  if (s.repulsion().active())
    log_.write(fmt::format("contact repulsion: strength {:.3g}, range {:.3g} a between membranes, {:.3g} a from the kernel's wall layer",
                           cfg_.repulsion.strength, s.repulsion().range(), s.repulsion().wall_range()));
  log_.write(fmt::format("corrections: volume {}; membranes kept {:.3g} a apart, control points {:.3g} a off the kernel's wall "
                         "layer ({} sweeps; 0: off)",
                         cfg_.correction.volume ? "restored every step" : "off", s.separation().min_gap(),
                         s.separation().wall_gap(), cfg_.correction.sweeps));
  const auto& kernel = ib::kernel_spec(cfg_.ib.kernel);
  const auto vc = cfg_.ib.velocity_correction;
  log_.write(fmt::format(
      "immersed boundary: {} kernel; velocity correction {} (ib.velocity_correction{})", kernel.name,
      config::to_string(vc),
      vc == config::VelocityCorrectionChoice::none
          ? ": the paper's plain interpolation, D about +8 % at h = a/6.4 and small G (docs/validation.md 1a)"
          : fmt::format(": beta {}{}", kernel.second_moment,
                        vc == config::VelocityCorrectionChoice::full ? fmt::format(", gamma {}", kernel.kink_coefficient) : std::string())));
  if (cfg_.flow.Re > 0)
    log_.write(fmt::format("Navier-Stokes viscous terms: {} (solver.viscous_scheme; dt / (Re h^2) = {:.3g})",
                           s.implicitness() == 1.0 ? "backward Euler" : "Crank-Nicolson", s.dt() / (cfg_.flow.Re * e.dx * e.dx)));
}

bool RunLoop::notify(const sim::Simulation& s, bool output, bool last) {
  StepEvent event{static_cast<long>(s.steps()), s.time(), output, last, nullptr};
  if (output) {
    record_.rows = s.capsule_rows();
    record_.steps = s.steps();
    record_.t = s.time();
    event.rows = &record_.rows;
  }
  bool wrote = false;
  for (auto& o : observers_) wrote = o->after_step(s, event) || wrote;
  return wrote;
}

void RunLoop::checkpoint(const sim::Simulation& s) {
  const std::filesystem::path f = s.write_checkpoint(dir_, fingerprint_);
  record_.checkpoint_step = s.steps();
  last_checkpoint_ = std::chrono::steady_clock::now();
  log_.write(fmt::format("checkpoint {} (step {}, t = {})", f.filename().string(), s.steps(), s.time()));
}

bool RunLoop::checkpoint_due(const sim::Simulation& s, bool last) const {
  const double minutes = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint_).count() / 60.0;
  return last || (cfg_.checkpoint.every > 0 && s.steps() % cfg_.checkpoint.every == 0) ||
         (cfg_.checkpoint.minutes > 0 && minutes >= cfg_.checkpoint.minutes);
}

// One step; an unstable one (with time.on_instability = "substep") goes back to since_output_
// with finer sub-steps (Simulation::retry_finer). True when the step was taken.
bool RunLoop::step_or_retry(sim::Simulation& s) {
  try {
    s.step();
    return true;
  } catch (const NumericalError& unstable) {
    if (cfg_.time.on_instability != config::InstabilityAction::substep) throw;
    if (!s.retry_finer(since_output_))
      throw NumericalError(fmt::format("{}; retried with up to {} sub-steps per step (time.max_substeps = {}) without "
                                       "getting past it (if the retries in log.txt show the jump no smaller at finer "
                                       "sub-steps, a control mesh has folded rather than the step being too long: "
                                       "capsflow mesh {} gives each cell's smallest angles)",
                                       unstable.what(), s.finest_retry(), cfg_.time.max_substeps, dir_.string()));
    log_.write(fmt::format("retry {}: {}; back to step {} (t = {:.6g}), on with {} sub-steps per step for {} shear-rate "
                           "times (time.on_instability)",
                           s.retries(), unstable.what(), s.steps(), s.time(), s.substeps(), cfg_.time.substep_window));
    return false;
  }
}

int RunLoop::run(sim::Simulation& s, long until) {
  const long end = until < 0 ? static_cast<long>(s.total_steps()) : std::min<long>(until, static_cast<long>(s.total_steps()));
  io::Progress progress(s.time(), cfg_.time.t_end, s.steps(), std::cerr, io::Progress::Options{io::stderr_is_terminal(), 0.5, 60.0});
  const bool may_retry = cfg_.time.on_instability == config::InstabilityAction::substep;
  if (!started_) {
    started_ = true;
    if (!resumed_) notify(s, true, false);
    // The state after the last step that wrote anything (a row, a snapshot, a checkpoint): an
    // unstable step goes back to it (Simulation::retry_finer), so nothing written is ever redone.
    if (may_retry) s.save_state_into(since_output_, fingerprint_);
    last_checkpoint_ = std::chrono::steady_clock::now();
  }
  while (s.steps() < end) {
    const int substeps = s.substeps();
    if (!step_or_retry(s)) continue;
    if (s.substeps() != substeps)
      log_.write(fmt::format("step {} (t = {:.6g}): {} from here, after {} shear-rate times without trouble", s.steps(), s.time(),
                             s.substeps() == 1 ? std::string("whole steps") : fmt::format("{} sub-steps per step", s.substeps()),
                             cfg_.time.substep_window));
    const bool last = s.steps() == s.total_steps();
    bool wrote = notify(s, s.steps() % cfg_.output.every == 0 || last, last);
    if (checkpoint_due(s, last)) checkpoint(s), wrote = true;
    if (wrote && may_retry) s.save_state_into(since_output_, fingerprint_);
    if (options_.progress) progress.update(s.steps(), s.time());
    const int signal = options_.stop_requested ? options_.stop_requested() : 0;
    if (signal != 0 && !last) {
      if (record_.checkpoint_step != s.steps()) checkpoint(s);  // (not twice: that would drop the older of the two kept)
      if (options_.progress) progress.finish(s.steps(), s.time());
      record_.steps = s.steps();
      record_.t = s.time();
      return signal;
    }
  }
  if (s.steps() < s.total_steps()) return 0;  // a part: more to come
  if (options_.progress) progress.finish(s.steps(), s.time());
  if (s.variable_viscosity())
    log_.write(fmt::format("variable viscosity: GMRES iterations per step max {}, mean {:.2f} ({} steps)",
                           s.max_krylov_iterations(), s.mean_krylov_iterations(), s.steps()));
  return 0;
}

void add_run_observers(RunLoop& loop, const config::Config& cfg, const std::filesystem::path& run_dir, io::RunLog& log,
                       const sim::Simulation& s, const std::optional<Continuation>& resumed) {
  loop.add(std::make_unique<TimeSeries>(run_dir, resumed));
  loop.add(std::make_unique<QualityWatch>(cfg.quality, log));
  loop.add(std::make_unique<ImageWatch>(cfg, log));
  loop.add(std::make_unique<ContactOutput>(cfg, run_dir, log, resumed));  // contacts.csv, overlap checks
  loop.add(std::make_unique<Snapshots>(cfg, run_dir, s, resumed));
}

}  // namespace capsflow::driver
