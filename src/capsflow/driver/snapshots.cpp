#include "capsflow/driver/snapshots.hpp"

#include <algorithm>

namespace capsflow::driver {

namespace {

// The last step of a schedule `every` at or before the checkpoint; -1 for a new run.
long kept_up_to(const std::optional<Continuation>& resumed, std::int64_t every) {
  if (!resumed) return -1;
  const long e = std::max<long>(1, static_cast<long>(every));
  return (resumed->step / e) * e;
}

bool due(long step, std::int64_t every, bool last) { return every > 0 && (step % every == 0 || last); }

}  // namespace

Snapshots::Snapshots(const config::Config& cfg, const std::filesystem::path& run_dir, const sim::Simulation& s,
                     const std::optional<Continuation>& resumed)
    : membranes_every_(cfg.output.membranes_every),
      fields_every_(cfg.output.fields_every),
      membranes_(run_dir, s.capsules(), kept_up_to(resumed, cfg.output.membranes_every), cfg.output.membranes_refine) {
  if (fields_every_ > 0) fields_.emplace(run_dir, s.grid(), s.base(), cfg.output.fields, kept_up_to(resumed, fields_every_));
}

bool Snapshots::after_step(const sim::Simulation& s, const StepEvent& event) {
  bool wrote = false;
  if (due(event.step, membranes_every_, event.last)) membranes_.write(event.step, event.t, s.capsules()), wrote = true;
  if (fields_ && due(event.step, fields_every_, event.last)) {
    fields_->write(s);  // on MPI slabs: every rank its levels
    wrote = true;
  }
  return wrote;
}

}  // namespace capsflow::driver
