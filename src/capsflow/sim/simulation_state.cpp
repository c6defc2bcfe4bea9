// The state of a simulation as a checkpoint (save_state, restore_state) and a branch from another
// run's checkpoint (start_from): docs/output.md, "Checkpoints".
#include <fmt/format.h>

#include <algorithm>
#include <array>

#include "capsflow/core/agreed_errors.hpp"
#include "capsflow/core/error.hpp"
#include "capsflow/core/mpi_session.hpp"
#include "capsflow/sim/simulation.hpp"

namespace capsflow::sim {

void Simulation::refuse_on_slabs(const char* what) const {
  if (slab_) throw UnsupportedError(std::string(what) + " are not yet supported on MPI slabs");
}

namespace {

// The step history of a Navier-Stokes stepper (NavierStokes, or SlabNavierStokes on MPI; the same
// accessors) as checkpoint array "ns_state": whether the previous advection is valid, t, steps.
template <class Stepper>
std::array<double, 3> ns_state_of(const Stepper& ns) {
  return {ns.has_previous_advection() ? 1.0 : 0.0, ns.time(), static_cast<double>(ns.steps())};
}

template <class Stepper>
void restore_ns_state(Stepper& ns, const std::vector<double>& st) {
  ns.set_previous_advection_valid(st.at(0) != 0.0);
  ns.set_time(st.at(1));
  ns.set_steps(static_cast<long>(st.at(2)));
}

void unflatten(const std::vector<double>& a, std::vector<Vec3>& v, const std::string& name) {
  if (a.size() != 3 * v.size())
    throw IoError(fmt::format("checkpoint array {} has {} values, this configuration needs {}", name, a.size(), 3 * v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = {a[3 * i], a[3 * i + 1], a[3 * i + 2]};
}

template <class Array>
void fill(Array& target, const std::vector<double>& a, const std::string& name) {
  if (a.size() != target.size())
    throw IoError(fmt::format("checkpoint array {} has {} values, this configuration needs {}", name, a.size(), target.size()));
  std::copy(a.begin(), a.end(), target.begin());
}

}  // namespace

// The cumulative displacements of the corrections (capsules.csv volume_shift, contact_shift).
// Checkpoints written before the corrections existed have none: the records then restart at 0.
void Simulation::restore_correction_records(const io::Checkpoint& c) {
  const std::size_t n = capsules_.size();
  for (const auto& [name, a] : c.arrays) {
    if (name == "volume_correction_shift" && (a.empty() || a.size() == n)) volume_correction_.set_cumulative_shift(a);
    if (name == "separation_shift" && (a.empty() || a.size() == 3 * n)) {
      std::vector<Vec3> v(a.size() / 3);
      unflatten(a, v, name);
      separation_.set_cumulative_shift(std::move(v));
    }
  }
}

io::Checkpoint Simulation::save_state(const std::string& fingerprint) const {
  command(Command::save_checkpoint);
  io::Checkpoint c;
  save_state_impl(c, fingerprint, FlowPart::whole);
  return c;
}

// On slabs the in-memory state for retries keeps each rank's own slab of the flow (and of the
// advection history): gathering the whole fields on rank 0 at every output would cost a whole grid there.
void Simulation::save_state_into(io::Checkpoint& c, const std::string& fingerprint) const {
  command(Command::save_spare);
  save_state_impl(c, fingerprint, slab_ ? FlowPart::slab : FlowPart::whole);
}

// On slabs every rank writes its own levels of the fields into the one shared file (parallel HDF5,
// io/checkpoint.hpp): no rank holds a whole grid.
std::filesystem::path Simulation::write_checkpoint(const std::filesystem::path& run_dir, const std::string& fingerprint,
                                                   int keep) const {
  if (!slab_) return io::write_checkpoint(run_dir, save_state(fingerprint), keep);
  command(Command::write_checkpoint);
  return write_own_levels(run_dir.string(), fingerprint, keep, leads_.on);
}

void Simulation::follow_write_checkpoint() const { (void)write_own_levels({}, {}, 0, true); }

// In a led run (`from_leader`) rank 0 sends the followers the directory, the fingerprint (which the
// checksum covers on every rank) and the number kept; then every rank writes.
std::filesystem::path Simulation::write_own_levels(std::string dir, std::string fingerprint, int keep, bool from_leader) const {
  if (from_leader) {
    broadcast(slab_->communicator(), dir);
    broadcast(slab_->communicator(), fingerprint);
    mpi_check(MPI_Bcast(&keep, 1, MPI_INT, 0, slab_->communicator()), "MPI_Bcast (checkpoint)");
  }
  io::Checkpoint c;
  save_state_impl(c, fingerprint, FlowPart::own_levels);
  return io::write_checkpoint(dir, c, keep, slab_->communicator());
}

// On slabs each rank reads its own levels of the fields from the file (a file of format 1, whose
// fields are whole, is read whole and each rank keeps its levels: SlabCoupling::restore_part).
io::CheckpointRead Simulation::restore_latest(const std::filesystem::path& run_dir) {
  if (!slab_) {
    io::CheckpointRead r = io::read_latest_checkpoint(run_dir);
    restore_state(r.checkpoint);
    r.checkpoint.arrays.clear(), r.checkpoint.fields.clear();  // (whole fields: not kept)
    return r;
  }
  command(Command::restore_latest);
  return restore_own_levels(run_dir.string(), leads_.on);
}

io::CheckpointRead Simulation::follow_restore_latest() { return restore_own_levels({}, true); }

io::CheckpointRead Simulation::restore_own_levels(std::string run_dir, bool from_leader) {
  if (from_leader) broadcast(slab_->communicator(), run_dir);
  const fluid::Slab& s = slab_->slab();
  const io::LevelChoice own = [&](const std::string& name, std::size_t levels) -> std::optional<io::LevelRange> {
    const auto l = SlabCoupling::field_location(name);
    if (!l) return std::nullopt;
    if (levels != static_cast<std::size_t>(grid_.levels(*l)))
      throw IoError(fmt::format("checkpoint field {} has {} levels, this grid {} (grid.cells)", name, levels, grid_.levels(*l)));
    const std::size_t count = own_levels(*l);
    return io::LevelRange{std::min(static_cast<std::size_t>(s.j0), levels), count};
  };
  io::CheckpointRead r = io::read_latest_checkpoint(run_dir, slab_->communicator(), own);
  on_every_rank(slab_->communicator(), [&] { restore_state_impl(r.checkpoint); });
  r.checkpoint.arrays.clear(), r.checkpoint.fields.clear();  // (the fingerprint, step and time are kept)
  return r;
}

// The levels of a field at `l` this rank writes and reads: its cells', and for y-faces the top
// wall's with the rank whose cells reach it (as fluid::gather_whole gathers them).
std::size_t Simulation::own_levels(fluid::Location l) const {
  const fluid::Slab& s = slab_->slab();
  const bool top = l == fluid::Location::y_face && s.nj > 0 && s.holds_top_wall(grid_);
  return static_cast<std::size_t>(s.nj + (top ? 1 : 0));
}

namespace {

void set_values(std::vector<double>& a, const std::vector<Vec3>& v) {
  a.resize(3 * v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    a[3 * i] = v[i].x;
    a[3 * i + 1] = v[i].y;
    a[3 * i + 2] = v[i].z;
  }
}

template <class Array>
void set_values(std::vector<double>& a, const Array& v) {
  a.assign(v.begin(), v.end());
}

}  // namespace

// A field of the state: the whole field (one process, or gathered on rank 0 of slabs), this rank's
// own levels, or its slab as it holds it (with the y-face above its cells: the retry's state).
// Stored as levels (io::FieldLevels) but in the slab's own form, which only this rank reads back.
void Simulation::save_field(io::Checkpoint& c, std::vector<double>& values, const std::string& name, fluid::Location l,
                            const fluid::RealArray& part, FlowPart how) const {
  const std::size_t plane = grid_.plane();
  switch (how) {
    case FlowPart::whole:
      if (slab_) fluid::gather_whole(grid_, slab_->slab(), slab_->communicator(), l, part, values);
      else set_values(values, part);
      if (!values.empty()) c.fields.push_back({name, plane, values.size() / plane, 0, values.size() / plane});
      return;
    case FlowPart::own_levels: {
      const std::size_t count = own_levels(l);
      values.assign(part.begin(), part.begin() + static_cast<std::ptrdiff_t>(count * plane));
      c.fields.push_back({name, plane, static_cast<std::size_t>(grid_.levels(l)),
                          std::min(static_cast<std::size_t>(slab_->slab().j0), static_cast<std::size_t>(grid_.levels(l))), count});
      return;
    }
    case FlowPart::slab: set_values(values, part); return;
  }
}

// The arrays in a fixed order; a Checkpoint filled before by this run is refilled in place (its
// names kept, its vectors reused): the in-memory snapshot of the run loop allocates nothing.
void Simulation::save_state_impl(io::Checkpoint& c, const std::string& fingerprint, FlowPart how) const {
  std::size_t next = 0;
  const auto slot = [&](const auto& name) -> std::vector<double>& {
    if (next == c.arrays.size()) c.arrays.emplace_back(name(), std::vector<double>{});
    return c.arrays[next++].second;
  };
  const auto field = [&](const char* name, fluid::Location l, const fluid::RealArray& part) {
    save_field(c, slot([name] { return std::string(name); }), name, l, part, how);
  };
  c.fingerprint = fingerprint;
  c.step = steps_;
  c.t = t_;
  c.fields.clear();
  set_values(slot([] { return std::string("simulation"); }),
             std::array<double, 4>{dt_, static_cast<double>(krylov_last_), static_cast<double>(krylov_max_),
                                   static_cast<double>(krylov_total_)});
  for (std::size_t k = 0; k < capsules_.size(); ++k) {
    const Capsule& cap = capsules_[k];
    set_values(slot([k] { return fmt::format("capsule_{}_x", k); }), cap.x);
    set_values(slot([k] { return fmt::format("capsule_{}_U_prev", k); }), cap.U_prev);
    set_values(slot([k] { return fmt::format("capsule_{}_has_prev", k); }),
               std::array<double, 1>{cap.has_previous_velocity ? 1.0 : 0.0});
    set_values(slot([k] { return fmt::format("capsule_{}_phase", k); }), std::array<double, 1>{phase_[k]});
  }
  set_values(slot([] { return std::string("volume_correction_shift"); }), volume_correction_.cumulative_shift());
  set_values(slot([] { return std::string("separation_shift"); }), separation_.cumulative_shift());
  set_values(slot([] { return std::string("step_recovery"); }),
             std::array<double, 5>{static_cast<double>(substeps_), static_cast<double>(substep_window_left_),
                                   static_cast<double>(retried_from_step_), static_cast<double>(retried_substeps_),
                                   static_cast<double>(retries_)});
  using fluid::Location;
  const fluid::FlowField& f = flow();
  field("flow_u_x", Location::x_face, f.u.x);
  field("flow_u_y", Location::y_face, f.u.y);
  field("flow_u_z", Location::z_face, f.u.z);
  field("flow_p", Location::centre, f.p);
  if (flow_rate_control_)  // the pressure gradient that holds the flow rate is state
    set_values(slot([] { return std::string("flow_rate_drive"); }), std::array<double, 1>{base_.drive});
  if (const fluid::SlabNavierStokes* sns = slab_ ? slab_->navier_stokes() : nullptr) {
    const auto& adv = sns->previous_advection();
    field("ns_advection_x", Location::x_face, adv.x);
    field("ns_advection_y", Location::y_face, adv.y);
    field("ns_advection_z", Location::z_face, adv.z);
    set_values(slot([] { return std::string("ns_state"); }), ns_state_of(*sns));
  }
  if (ns_) {
    const fluid::NavierStokes& ns = *ns_;
    const auto& adv = ns.previous_advection();
    field("ns_advection_x", Location::x_face, adv.x);
    field("ns_advection_y", Location::y_face, adv.y);
    field("ns_advection_z", Location::z_face, adv.z);
    set_values(slot([] { return std::string("ns_state"); }), ns_state_of(ns));
  }
  c.arrays.resize(next);
}

void Simulation::restore_state(const io::Checkpoint& c) {
  if (leads_.on) {  // the followers get the state without the fields, then their own levels of them
    command(Command::restore);
    io::Checkpoint light;
    light.fingerprint = c.fingerprint;
    light.step = c.step;
    light.t = c.t;
    for (const auto& [name, a] : c.arrays)
      light.arrays.emplace_back(name, SlabCoupling::field_location(name) ? std::vector<double>{} : a);
    broadcast(slab_->communicator(), light);
    slab_->share_fields(&c, light);
  }
  restore_state_impl(c);
}

void Simulation::restore_state_impl(const io::Checkpoint& c) {
  const auto& sim = c.array("simulation");
  if (sim.size() != 4 || sim[0] != dt_)
    throw IoError(fmt::format("checkpoint time step {} differs from this run's {}", sim.empty() ? 0.0 : sim[0], dt_));
  steps_ = c.step;
  t_ = c.t;
  krylov_last_ = static_cast<int>(sim[1]);
  krylov_max_ = static_cast<int>(sim[2]);
  krylov_total_ = static_cast<long>(sim[3]);
  for (std::size_t k = 0; k < capsules_.size(); ++k) {
    Capsule& cap = capsules_[k];
    unflatten(c.array(fmt::format("capsule_{}_x", k)), cap.x, fmt::format("capsule_{}_x", k));
    unflatten(c.array(fmt::format("capsule_{}_U_prev", k)), cap.U_prev, fmt::format("capsule_{}_U_prev", k));
    cap.has_previous_velocity = c.array(fmt::format("capsule_{}_has_prev", k)).at(0) != 0.0;
    phase_[k] = c.array(fmt::format("capsule_{}_phase", k)).at(0);
  }
  restore_correction_records(c);
  restore_step_recovery(c);
  if (slab_) {
    using fluid::Location;
    const fluid::Slab& s = slab_->slab();
    fluid::FlowField& f = slab_->flow();
    SlabCoupling::restore_part(grid_, s, Location::x_face, c.array("flow_u_x"), f.u.x, "flow_u_x");
    SlabCoupling::restore_part(grid_, s, Location::y_face, c.array("flow_u_y"), f.u.y, "flow_u_y");
    SlabCoupling::restore_part(grid_, s, Location::z_face, c.array("flow_u_z"), f.u.z, "flow_u_z");
    SlabCoupling::restore_part(grid_, s, Location::centre, c.array("flow_p"), f.p, "flow_p");
    if (fluid::SlabNavierStokes* sns = slab_->navier_stokes()) {
      auto& adv = sns->previous_advection();
      SlabCoupling::restore_part(grid_, s, Location::x_face, c.array("ns_advection_x"), adv.x, "ns_advection_x");
      SlabCoupling::restore_part(grid_, s, Location::y_face, c.array("ns_advection_y"), adv.y, "ns_advection_y");
      SlabCoupling::restore_part(grid_, s, Location::z_face, c.array("ns_advection_z"), adv.z, "ns_advection_z");
      restore_ns_state(*sns, c.array("ns_state"));
    }
    slab_->refresh_top_face();
  } else {
    fluid::FlowField& f = ns_ ? ns_->flow() : stokes_flow_;
    fill(f.u.x, c.array("flow_u_x"), "flow_u_x");
    fill(f.u.y, c.array("flow_u_y"), "flow_u_y");
    fill(f.u.z, c.array("flow_u_z"), "flow_u_z");
    fill(f.p, c.array("flow_p"), "flow_p");
  }
  if (flow_rate_control_)
    for (const auto& [name, a] : c.arrays)
      if (name == "flow_rate_drive" && a.size() == 1) base_.drive = a[0];
  if (ns_) {
    auto& adv = ns_->previous_advection();
    fill(adv.x, c.array("ns_advection_x"), "ns_advection_x");
    fill(adv.y, c.array("ns_advection_y"), "ns_advection_y");
    fill(adv.z, c.array("ns_advection_z"), "ns_advection_z");
    restore_ns_state(*ns_, c.array("ns_state"));
  }
}


namespace {

bool has_array(const io::Checkpoint& c, const std::string& name) {
  return std::any_of(c.arrays.begin(), c.arrays.end(), [&](const auto& a) { return a.first == name; });
}

long capsules_in(const io::Checkpoint& c) {
  long n = 0;
  while (has_array(c, fmt::format("capsule_{}_x", n))) ++n;
  return n;
}

}  // namespace

void Simulation::start_from(const io::Checkpoint& c, const std::string& source) {
  refuse_on_slabs("branches of a run (capsflow run --from)");
  const auto refuse = [&](const std::string& why) {
    throw ConfigError(fmt::format("--from {}: {}", source, why));
  };
  const auto& sim = c.array("simulation");
  if (sim.size() != 4) refuse("not a checkpoint of a run with capsules (no simulation record)");
  const long n = capsules_in(c);
  if (n != static_cast<long>(capsules_.size()))
    refuse(fmt::format("the checkpoint holds {} capsules, this configuration {}; a branch keeps the capsules "
                       "(capsule, suspension.count)",
                       n, capsules_.size()));
  for (std::size_t k = 0; k < capsules_.size(); ++k) {
    const std::size_t values = c.array(fmt::format("capsule_{}_x", k)).size();
    if (values != 3 * capsules_[k].x.size())
      refuse(fmt::format("capsule {} has {} control points in the checkpoint, {} in this configuration; a branch keeps "
                         "the control meshes (capsule.base, capsule.level)",
                         k, values / 3, capsules_[k].x.size()));
  }
  const fluid::FlowField& f = ns_ ? ns_->flow() : stokes_flow_;
  if (c.array("flow_p").size() != f.p.size())
    refuse(fmt::format("its pressure field has {} values, this grid {}; a branch keeps grid.cells", c.array("flow_p").size(),
                       f.p.size()));
  if (has_array(c, "ns_state") != static_cast<bool>(ns_))
    refuse(ns_ ? "it was written by a Stokes run (flow.Re = 0), this one has inertia; a branch keeps the kind of flow"
               : "it was written by a Navier-Stokes run (flow.Re > 0), this one is Stokes; a branch keeps the kind of flow");
  const double t0 = c.t, steps0 = std::round(t0 / dt_);
  if (std::abs(steps0 * dt_ - t0) > 1e-9 * std::max(1.0, t0))
    refuse(fmt::format("its time t = {} is not a whole number of this run's time steps (dt = {}); choose time.dt so that "
                       "{} / dt is a whole number, e.g. {}",
                       config::format_real(t0), config::format_real(dt_), config::format_real(t0),
                       config::format_real(sim[0] / 2)));
  if (static_cast<long>(steps0) >= total_steps_)
    refuse(fmt::format("its time t = {} is not before time.t_end = {}; give a later time.t_end", config::format_real(t0),
                       config::format_real(cfg_.time.t_end)));
  if (sim[0] == dt_) {
    restore_state(c);
    return;
  }
  io::Checkpoint same_step = c;  // the state with this run's step and no multistep history
  same_step.step = static_cast<long>(steps0);
  for (auto& [name, a] : same_step.arrays) {
    if (name == "simulation") a[0] = dt_;
    if (name.size() > 9 && name.compare(name.size() - 9, 9, "_has_prev") == 0) a.assign(1, 0.0);
    if (name == "ns_state") a = {0.0, t0, steps0};
    if (name == "step_recovery") a = {1.0, 0.0, -1.0, 1.0, 0.0};
  }
  restore_state(same_step);
}

}  // namespace capsflow::sim
