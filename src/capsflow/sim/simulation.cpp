#include "capsflow/sim/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <utility>
#include <variant>

#include "capsflow/core/error.hpp"
#include "capsflow/core/mpi_session.hpp"
#include "capsflow/ib/transfer.hpp"
#include "capsflow/ib/velocity_correction.hpp"
#include "capsflow/membrane/element_strain.hpp"
#include "capsflow/mesh/vertex_measures.hpp"
#include "capsflow/sim/capsule_loop.hpp"
#include "capsflow/sim/face_lattices.hpp"
#include "capsflow/sim/marker_phase.hpp"
#include "capsflow/sim/viscosity_contrast.hpp"
#include "capsflow/subdivision/surface_geometry.hpp"

namespace capsflow::sim {

namespace {

fluid::Grid make_grid(const config::Config& cfg) {
  const auto& L = cfg.domain.size;
  const auto& N = cfg.grid.cells;
  return fluid::Grid(static_cast<int>(N[0]), static_cast<int>(N[1]), static_cast<int>(N[2]), L[0], L[1], L[2]);
}

fluid::Planning planning_of(const config::Config& cfg) {
  return cfg.solver.fft_planning == config::FftPlanning::measure ? fluid::Planning::measure : fluid::Planning::estimate;
}

}  // namespace

double viscous_implicitness(const config::Config& cfg, double dt) {
  const double h = cfg.smallest_spacing();
  const auto s = cfg.solver.viscous_scheme;
  const auto scheme = s == config::ViscousSchemeChoice::crank_nicolson   ? fluid::ViscousScheme::crank_nicolson
                      : s == config::ViscousSchemeChoice::backward_euler ? fluid::ViscousScheme::backward_euler
                                                                         : fluid::ViscousScheme::automatic;
  return fluid::viscous_implicitness(scheme, cfg.flow.Re, dt, h);
}

fluid::BaseFlow base_flow(const config::Config& cfg) {
  const double ly = cfg.domain.size[1];
  switch (cfg.flow.base) {
    case config::BaseFlowChoice::shear: return fluid::BaseFlow::shear();
    case config::BaseFlowChoice::poiseuille: return fluid::BaseFlow::poiseuille(ly);
    case config::BaseFlowChoice::couette_poiseuille:
      return fluid::BaseFlow::couette_poiseuille(ly, cfg.flow.wall_speed_bottom, cfg.flow.wall_speed_top,
                                                 cfg.flow.pressure_gradient);
  }
  throw ConfigError("flow.base: unknown base flow");
}

StepEstimate stable_time_step(const config::Config& cfg) {
  StepEstimate e{};
  const double h = cfg.smallest_spacing();
  e.dx = h;
  e.elastic = e.bending = 1e300;
  for (const auto& c : cfg.capsules) {
    const double slow = std::min(1.0, 0.5 * (1.0 + c.viscosity_ratio));  // (1 + lambda)/2, never above 1
    e.elastic = std::min(e.elastic, slow * c.Ca() * h);
    const double kappa_B = c.bending / c.G;  // in mu shear rate a^3 (membrane/model.hpp)
    if (kappa_B > 0) e.bending = std::min(e.bending, slow * h * h * h / kappa_B);
  }
  const double u_max = base_flow(cfg).max_speed(cfg.domain.size[1]);
  e.advective = u_max > 0 ? 0.25 * h / u_max : 1e300;  // fluid at rest: no advective limit
  const auto& rep = cfg.repulsion;
  const RepulsionRanges r = repulsion_ranges(rep, h);
  e.repulsion = rep.strength > 0 ? 2.0 * std::min(r.range, r.wall_range) / rep.strength : 1e300;
  e.dt = std::min({e.elastic, e.bending, e.advective, e.repulsion, cfg.time.t_end});
  return e;
}

Simulation::Simulation(const config::Config& cfg, int threads, std::optional<double> dt_override, MPI_Comm comm,
                       RankRole role)
    : cfg_(cfg),
      grid_(make_grid(cfg)),
      base_(base_flow(cfg)),
      // On slabs the whole-grid fields are not made (sim/slab_coupling.hpp holds the slab's).
      f_(comm == MPI_COMM_NULL ? fluid::StaggeredVector(grid_) : fluid::StaggeredVector()),
      mu_(comm == MPI_COMM_NULL ? fluid::ViscosityField(grid_) : fluid::ViscosityField()),
      repulsion_(cfg.repulsion, cfg.smallest_spacing(), cfg.domain.size[0], cfg.domain.size[1], cfg.domain.size[2],
                 cfg.ib.half_width() * grid_.hy),
      volume_correction_(cfg.correction.volume),
      separation_(cfg.correction, cfg.smallest_spacing(), cfg.domain.size[0], cfg.domain.size[1], cfg.domain.size[2],
                  cfg.ib.half_width() * grid_.hy) {
  if (comm != MPI_COMM_NULL) SlabCoupling::check_supported(cfg, comm);  // before anything is made
  for (const auto& c : cfg.capsules) {
    capsules_.push_back(make_capsule(c, capsules_));
    marker_names_.push_back(fmt::format("capsule {} control point", capsules_.size() - 1));
    quadrature_names_.push_back(fmt::format("capsule {} quadrature point", capsules_.size() - 1));
  }
  make_face_lattices(grid_, lattice_);
  transfer_.emplace(std::array<ib::Lattice, 3>{lattice_[0], lattice_[1], lattice_[2]}, cfg.ib.kernel);
  marker_sets_.resize(capsules_.size());
  force_errors_.resize(capsules_.size());
  force_sets_.resize(capsules_.size());
  velocity_sets_.resize(capsules_.size());
  // On slabs the correction is sim/slab_coupling.hpp's: no whole-grid buffers here.
  marker_velocity_.emplace(grid_, cfg.ib.kernel,
                           comm == MPI_COMM_NULL ? cfg.ib.velocity_correction : config::VelocityCorrectionChoice::none);
  for (const auto& c : capsules_) kink_viscosity_.push_back(ib::kink_viscosity(c.viscosity_ratio));
  if (cfg.ib.velocity_correction == config::VelocityCorrectionChoice::full) {
    marker_normals_.resize(capsules_.size());
    for (std::size_t c = 0; c < capsules_.size(); ++c) marker_normals_[c].resize(capsules_[c].x.size());
  }
  estimate_ = stable_time_step(cfg);
  const double dt0 = dt_override ? *dt_override : cfg.time.dt.value_or(estimate_.dt);
  total_steps_ = std::max(1L, static_cast<long>(std::ceil(cfg.time.t_end / dt0 - 1e-9)));
  dt_ = dt_override ? *dt_override : cfg.time.t_end / static_cast<double>(total_steps_);
  substep_window_ = std::max(1L, std::lround(cfg.time.substep_window / dt_));
  const auto planning = planning_of(cfg);
  const ViscosityContrast contrast = viscosity_contrast(cfg);
  const bool variable = contrast.any();
  const double mu0 = contrast.mu0();
  const fluid::KrylovOptions krylov = krylov_options(cfg);
  if (comm != MPI_COMM_NULL) {  // the fluid on slabs, Stokes or Navier-Stokes (sim/slab_coupling.hpp)
    const bool lead = role == RankRole::leader && mpi_rank(comm) == 0 && mpi_size(comm) > 1;
    if (lead) {
      announce_simulation(comm, cfg, threads, dt_override);
      try {
        slab_ = std::make_unique<SlabCoupling>(cfg, grid_, base_, comm, threads, planning, dt_, viscous_implicitness(cfg, dt_));
      } catch (...) {
        agree(comm, false);  // the followers drop theirs (sim/followers.cpp)
        throw;
      }
      if (!agree(comm, true)) throw Error(ErrorCategory::numerical, "a follower rank could not build its simulation");
      leads_.on = true;
    } else {
      slab_ = std::make_unique<SlabCoupling>(cfg, grid_, base_, comm, threads, planning, dt_, viscous_implicitness(cfg, dt_));
    }
  }
  if (slab_) owners_ = CapsuleOwners(grid_, comm);
  if (cfg.flow.Re > 0 && !slab_) {
    ns_ = std::make_unique<fluid::NavierStokes>(grid_, cfg.flow.Re, dt_, threads, planning, viscous_implicitness(cfg, dt_),
                                                base_);
    if (cfg.flow.initial == config::InitialFlow::rest) ns_->set_rest();
    else ns_->set_laminar();
    if (variable) ns_->enable_variable_viscosity(mu0, krylov);
  } else if (!slab_) {
    if (variable)
      variable_stokes_ =
          std::make_unique<fluid::VariableViscositySolver>(grid_, 0.0, 1.0, mu0, krylov, threads, planning, base_);
    else stokes_ = std::make_unique<fluid::StokesSolver>(grid_, fluid::StokesCoefficients{0.0, 1.0}, threads, planning);
    stokes_flow_ = fluid::FlowField(grid_);
    fluid::set_laminar(grid_, base_, stokes_flow_);
  }
  if (cfg.flow.drive == config::DriveChoice::flow_rate) {
    if (variable) throw ConfigError("flow.drive = \"flow_rate\" needs viscosity_ratio = 1 in every capsule");
    held_flow_rate_ = base_.laminar_flow_rate(grid_);
    if (cfg.flow.Re > 0) flow_rate_control_.emplace(grid_, cfg.flow.Re / dt_, viscous_implicitness(cfg, dt_));
    else flow_rate_control_.emplace(grid_, 0.0, 1.0);
  }
  if (variable && slab_) {  // on this rank's centre levels (sim/indicator.hpp)
    indicator_ = std::make_unique<IndicatorBuilder>(grid_, slab_->communicator(), threads, planning, cfg.ib.kernel);
    indicator_field_.assign(slab_->slab().size(grid_, fluid::Location::centre), 0.0);
    viscosity_excess_.assign(indicator_field_.size(), 0.0);
  } else if (variable) {
    indicator_ = std::make_unique<IndicatorBuilder>(grid_, threads, planning, cfg.ib.kernel);
    indicator_field_.assign(grid_.size(fluid::Location::centre), 0.0);
    viscosity_excess_.assign(grid_.size(fluid::Location::centre), 0.0);
  }
  for (const auto& c : capsules_) {
    std::vector<subdivision::SurfaceJet> jets;
    c.stencils->evaluate(c.x, jets);
    initial_volume_.push_back(subdivision::integrate(*c.stencils, jets).volume);
    reference_jets_.emplace_back();
    c.stencils->evaluate(c.reference, reference_jets_.back());  // the stress-free state (sim/capsule.hpp)
    volume_.push_back(initial_volume_.back());
    energy_.push_back(0.0);  // as the forces' record before their first compute
    marker_.push_back(choose_marker(c.x));
    phase_.push_back(marker_angle(c.x[marker_.back()], mean_point(c.x)));
  }
  volume_correction_.reserve(capsules_);
}

Simulation::~Simulation() {
  try {
    if (leads_.on && mpi_active()) command(Command::end);
  } catch (...) {  // (a destructor may be running during an exception)
  }
}

void Simulation::track_markers() {
  for (std::size_t c = 0; c < capsules_.size(); ++c) {
    const auto& x = capsules_[c].x;
    phase_[c] = unwrap_near(marker_angle(x[marker_[c]], mean_point(x)), phase_[c]);
  }
}

const fluid::FlowField& Simulation::flow() const {
  if (slab_) return slab_->flow();
  return ns_ ? ns_->flow() : stokes_flow_;
}

// Membrane forces of every capsule first: the repulsion needs all their limit surfaces. One
// thread per capsule (sim/capsule_loop.hpp); the forces do not depend on the thread count (every
// per-point and per-vertex sum has a fixed order: membrane/forces.cpp). On MPI slabs each rank
// computes the capsules it owns (sim/capsule_owners.hpp) and then every rank gets their forces,
// volumes and energies from the owners: the same bits as one process.
void Simulation::compute_forces() {
  const int n = static_cast<int>(capsules_.size());
  owners_.assign(capsules_);
  for_each_capsule(n, [this](int c) {
    if (!owners_.mine(c)) return;
    try {
      capsules_[c].forces->compute(capsules_[c].x, capsules_[c].F);
      volume_[c] = subdivision::integrate(*capsules_[c].stencils, capsules_[c].forces->jets()).volume;
      energy_[c] = capsules_[c].forces->last_in_plane_energy() + capsules_[c].forces->last_bending_energy();
    } catch (...) {
      force_errors_[c] = std::current_exception();  // (an exception may not leave a parallel region)
    }
  });
  for (int c = 0; c < n; ++c) {
    if (!owners_.mine(c) || force_errors_[c]) continue;
    try {
      check_membrane(c);
    } catch (...) {
      force_errors_[c] = std::current_exception();
    }
  }
  owners_.throw_first(force_errors_);  // in capsule order: the same first error for any thread or rank count
  repulsion_.add(capsules_, owners_);
  owners_.share([this](std::size_t c) { return &capsules_[c].F; }, {&volume_, &energy_});
}

// The kernel weights of every marker at X^n once (ib/marker_transfer.hpp), then the three force
// components onto the three face grids in one pass; interpolate_velocities() reuses the weights.
void Simulation::spread_forces() {
  for (std::size_t c = 0; c < capsules_.size(); ++c) {
    marker_sets_[c] = &capsules_[c].x;
    force_sets_[c] = &capsules_[c].F;
  }
  if (slab_) {
    slab_->spread(*transfer_, marker_sets_, marker_names_, force_sets_, base_.drive_force());
    if (cfg_.ib.velocity_correction != config::VelocityCorrectionChoice::full) return;
    for_each_capsule(static_cast<int>(capsules_.size()), [this](int c) {
      mesh::vertex_normals(capsules_[c].mesh.faces, capsules_[c].x, marker_normals_[c]);
    });
    slab_->spread_tangential(*transfer_, marker_normals_, force_sets_);
    return;
  }
  // f = the pressure gradient as a body force (0 in shear) + the membranes' force, set and spread
  // in one parallel region. y: the lattice starts at the first interior face; the wall levels of
  // f_.y are 0 from the construction and nothing writes them.
  transfer_->locate_and_spread(marker_sets_, marker_names_, force_sets_,
                               {f_.x.data(), f_.y.data() + grid_.plane(), f_.z.data()}, base_.drive_force(),
                               &spread_record_);
  if (!marker_velocity_->needs_normals()) return;
  // The kink term's g_I at X^n (sim/marker_velocity.hpp), with the control-mesh normals there.
  for_each_capsule(static_cast<int>(capsules_.size()), [this](int c) {
    mesh::vertex_normals(capsules_[c].mesh.faces, capsules_[c].x, marker_normals_[c]);
  });
  marker_velocity_->spread_tangential(*transfer_, marker_normals_, force_sets_);
}

// Blow-up checks on the forces just computed at X^n, before they reach the
// fluid: a non-finite force (a degenerate element, or NaN positions), and a
// volume that drifted more than time.max_volume_change from the initial one
// (the immersed boundary leaks volume slowly, an unstable membrane fast). The
// volume is that of the limit surface the forces were evaluated on.
void Simulation::check_membrane(std::size_t c) const {
  const Capsule& cap = capsules_[c];
  for (std::size_t i = 0; i < cap.F.size(); ++i)
    if (!std::isfinite(cap.F[i].x) || !std::isfinite(cap.F[i].y) || !std::isfinite(cap.F[i].z))
      throw NumericalError(fmt::format(
          "the run went unstable at step {} (t = {:.6g}): capsule {} vertex {} has a non-finite membrane force "
          "({}, {}, {}) at position ({:.6g}, {:.6g}, {:.6g}); reduce time.dt (now {:.3g}) or refine the mesh",
          steps_ + 1, t_, c, i, cap.F[i].x, cap.F[i].y, cap.F[i].z, cap.x[i].x, cap.x[i].y, cap.x[i].z, dt_));
  const double limit = cfg_.time.max_volume_change;
  if (limit <= 0) return;
  const double change = volume_[c] / initial_volume_[c] - 1.0;
  if (!(std::abs(change) <= limit))
    throw NumericalError(fmt::format(
        "the run went unstable at step {} (t = {:.6g}): capsule {} changed its volume by {:.3g} % from the initial "
        "{:.6g} a^3, more than time.max_volume_change = {:.3g} %; reduce time.dt (now {:.3g}) or refine the grid",
        steps_ + 1, t_, c, 100.0 * change, initial_volume_[c], 100.0 * limit, dt_));
}

// mu = 1 + sum_c (lambda_c - 1) I_c (the paper states lambda but gives no equation for mu; the front-tracking indicator of Tryggvason et al. 2001, one per capsule). Each I_c
// is clipped to [0, 1]: the discrete indicator over- and undershoots by up to 0.3 % next to the
// surface (sim/indicator.hpp), which would put mu slightly outside [min(1, lambda), max(1, lambda)],
// the range of the two fluids and the range the GMRES preconditioner viscosity was chosen for.
// The clip changes the integral of mu - 1 by a few 1e-3 relative (tests/sim/indicator_test.cpp).
void Simulation::build_viscosity() {
  std::fill(viscosity_excess_.begin(), viscosity_excess_.end(), 0.0);
  for (std::size_t c = 0; c < capsules_.size(); ++c) {
    const Capsule& cap = capsules_[c];
    if (cap.viscosity_ratio == 1.0) continue;
    // The forces of this step were computed at cap.x: reuse their surface jets. On slabs only the
    // capsule's owner computed them; every rank evaluates the same jets (the same bits) itself.
    if (slab_) indicator_->compute(*cap.stencils, cap.x, indicator_field_, quadrature_names_[c]);
    else indicator_->compute(*cap.stencils, cap.forces->jets(), indicator_field_, quadrature_names_[c]);
    const double excess = cap.viscosity_ratio - 1.0;
    for (std::size_t q = 0; q < indicator_field_.size(); ++q)
      viscosity_excess_[q] += excess * std::clamp(indicator_field_[q], 0.0, 1.0);
  }
  if (slab_) slab_->set_viscosity(viscosity_excess_);       // its levels and their halo
  else mu_.assign_indicator(grid_, viscosity_excess_, 2.0);  // 1 + (2 - 1) * excess
}

void Simulation::solve_fluid() {
  if (slab_ && !indicator_) {
    slab_->solve(base_);
    if (flow_rate_control_) base_.drive += slab_->hold_flow_rate(*flow_rate_control_, held_flow_rate_);
    return;
  }
  if (!indicator_) {
    if (ns_) ns_->step(f_);
    else stokes_->solve(f_, stokes_flow_, base_);
    // The flow rate back to its target: the solve with the pressure gradient G + dG (exact, linear).
    if (flow_rate_control_)
      base_.drive += flow_rate_control_->correct(ns_ ? ns_->flow().u : stokes_flow_.u, held_flow_rate_);
    return;
  }
  build_viscosity();
  const fluid::KrylovReport r = slab_ ? slab_->solve_variable()
                                : ns_ ? ns_->step(f_, mu_)
                                      : variable_stokes_->solve(mu_, f_, stokes_flow_);
  krylov_last_ = r.iterations;
  krylov_max_ = std::max(krylov_max_, r.iterations);
  krylov_total_ += r.iterations;
}

// U^n at the markers X^n located by spread_forces(), corrected as cfg.ib.velocity_correction asks.
void Simulation::interpolate_velocities() {
  for (std::size_t c = 0; c < capsules_.size(); ++c) velocity_sets_[c] = &capsules_[c].U;
  if (slab_) {
    slab_->interpolate(*transfer_, velocity_sets_, base_);
    slab_->add_kink_terms(marker_normals_, kink_viscosity_, velocity_sets_);
    return;
  }
  marker_velocity_->interpolate(*transfer_, flow().u, base_.u_bottom(grid_.ly), base_.u_top(grid_.ly), marker_normals_,
                                kink_viscosity_, velocity_sets_);
}

// X^{n+1} = X^n + dt (3/2 U^n - 1/2 U^{n-1}), with the check that no marker moved more than
// half a grid cell.
void Simulation::advance_markers(double step) {
  const double h = std::min({grid_.hx, grid_.hy, grid_.hz});
  for (std::size_t c = 0; c < capsules_.size(); ++c) {
    Capsule& cap = capsules_[c];
    for (std::size_t i = 0; i < cap.x.size(); ++i) {
      const Vec3 v = cap.has_previous_velocity ? 1.5 * cap.U[i] - 0.5 * cap.U_prev[i] : cap.U[i];
      const Vec3 dx = step * v;
      const double moved = norm(dx);
      if (!std::isfinite(moved) || moved > 0.5 * h)
        throw NumericalError(fmt::format(
            "the run went unstable at step {} (t = {:.6g}): capsule {} control point {} moved {:.3g} a in one {} "
            "(more than half a grid cell, {:.3g} a); reduce time.dt (now {:.3g}; the estimate was {:.3g})",
            steps_ + 1, t_, c, i, moved, substeps_ > 1 ? fmt::format("sub-step of {:.3g}", step) : "step", 0.5 * h,
            dt_, estimate_.dt));
      cap.x[i] += dx;
    }
    std::swap(cap.U, cap.U_prev);
    cap.has_previous_velocity = true;
  }
}

void Simulation::sub_step(double h) {
  compute_forces();
  spread_forces();
  solve_fluid();
  interpolate_velocities();
  advance_markers(h);
  separation_.apply(capsules_, owners_);
  volume_correction_.project(capsules_, initial_volume_, owners_);  // last: what the advance and the separation leaked
  track_markers();
}

void Simulation::step() {
  command(Command::step);
  const double h = dt_ / substeps_;
  for (int j = 1; j < substeps_; ++j) {
    sub_step(h);
    t_ = static_cast<double>(steps_) * dt_ + j * h;
  }
  sub_step(h);
  t_ = static_cast<double>(++steps_) * dt_;
  if (substeps_ > 1 && --substep_window_left_ <= 0) {  // a window without trouble: try the coarser step
    set_substeps(substeps_ / 2);
    substep_window_left_ = substeps_ > 1 ? substep_window_ : 0;
  }
}

void Simulation::apply_substeps(int m) {
  if (m == substeps_) return;
  substeps_ = m;
  const double h = dt_ / m;
  if (ns_) ns_->set_time_step(h, viscous_implicitness(cfg_, h));
  if (slab_ && slab_->navier_stokes()) slab_->navier_stokes()->set_time_step(h, viscous_implicitness(cfg_, h));
  if (cfg_.flow.Re > 0 && flow_rate_control_)  // whole grid or slabs
    flow_rate_control_->set_coefficients(cfg_.flow.Re / h, viscous_implicitness(cfg_, h));
}

std::optional<double> Simulation::held_flow_rate() const {
  if (!flow_rate_control_) return std::nullopt;
  return held_flow_rate_;
}

void Simulation::set_substeps(int m) {
  apply_substeps(m);
  for (auto& cap : capsules_) cap.has_previous_velocity = false;  // U^{n-1} is a step of another length back
  if (ns_) ns_->set_previous_advection_valid(false);
  if (slab_ && slab_->navier_stokes()) slab_->navier_stokes()->set_previous_advection_valid(false);
}

bool Simulation::retry_finer(const io::Checkpoint& snapshot) {
  command(Command::retry);  // the followers retry from their own copy of the snapshot (save_spare)
  if (cfg_.time.on_instability != config::InstabilityAction::substep) return false;
  const auto& rec = snapshot.array("step_recovery");
  int m = 2 * std::max(substeps_, static_cast<int>(rec.at(0)));
  // Back to the same state again (the trouble came back after the sub-steps were halved, before
  // the next output): finer than last time, so that the retries from one state end.
  if (snapshot.step == retried_from_step_) m = std::max(m, 2 * retried_substeps_);
  if (m > cfg_.time.max_substeps) return false;
  restore_state_impl(snapshot);
  set_substeps(m);
  substep_window_left_ = substep_window_;
  retried_from_step_ = snapshot.step;
  retried_substeps_ = m;
  ++retries_;
  return true;
}

void Simulation::restore_step_recovery(const io::Checkpoint& c) {
  // Checkpoints from before the retries: whole steps; from before the retry count (4 values): 0 retries.
  std::array<double, 5> r{1.0, 0.0, -1.0, 1.0, 0.0};
  for (const auto& [name, a] : c.arrays)
    if (name == "step_recovery" && (a.size() == 4 || a.size() == 5)) std::copy(a.begin(), a.end(), r.begin());
  apply_substeps(static_cast<int>(r[0]));  // the restored histories belong to this step length
  substep_window_left_ = static_cast<long>(r[1]);
  retried_from_step_ = static_cast<long>(r[2]);
  retried_substeps_ = static_cast<int>(r[3]);
  retries_ = static_cast<long>(r[4]);
}

}  // namespace capsflow::sim
