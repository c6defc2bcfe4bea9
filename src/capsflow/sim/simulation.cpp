#include "capsflow/sim/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "capsflow/core/error.hpp"
#include "capsflow/ib/transfer.hpp"
#include "capsflow/subdivision/surface_geometry.hpp"

namespace capsflow::sim {

namespace {

fluid::Grid make_grid(const config::Config& cfg) {
  const auto& L = cfg.domain.size;
  const auto& N = cfg.grid.cells;
  return fluid::Grid(static_cast<int>(N[0]), static_cast<int>(N[1]), static_cast<int>(N[2]), L[0], L[1], L[2]);
}

// The face grids as the immersed boundary sees them (fluid/grid.hpp has the
// positions). The y-faces skip the two wall levels, where v = 0 is imposed:
// a kernel that would touch them is a kernel reaching into a wall.
void make_lattices(const fluid::Grid& g, ib::Lattice (&L)[3]) {
  const ib::Axis x_face{g.nx, -g.lx / 2, g.hx, true}, x_mid{g.nx, -g.lx / 2 + g.hx / 2, g.hx, true};
  const ib::Axis z_face{g.nz, -g.lz / 2, g.hz, true}, z_mid{g.nz, -g.lz / 2 + g.hz / 2, g.hz, true};
  const ib::Axis y_mid{g.ny, -g.ly / 2 + g.hy / 2, g.hy, false}, y_inner{g.ny - 1, -g.ly / 2 + g.hy, g.hy, false};
  L[0] = {x_face, y_mid, z_mid};
  L[1] = {x_mid, y_inner, z_mid};
  L[2] = {x_mid, y_mid, z_face};
}

}  // namespace

StepEstimate stable_time_step(const config::Config& cfg, const std::vector<Capsule>& /*capsules*/) {
  StepEstimate e{};
  double h = 1e300;
  for (int d = 0; d < 3; ++d) h = std::min(h, cfg.domain.size[d] / static_cast<double>(cfg.grid.cells[d]));
  e.dx = h;
  e.elastic = e.bending = 1e300;
  for (const auto& c : cfg.capsules) {
    e.elastic = std::min(e.elastic, c.Ca() * h);
    const double kappa_B = c.bending / c.G;  // in mu shear rate a^3 (membrane/model.hpp)
    if (kappa_B > 0) e.bending = std::min(e.bending, h * h * h / kappa_B);
  }
  e.advective = 0.25 * h / (0.5 * cfg.domain.size[1]);
  e.dt = std::min({e.elastic, e.bending, e.advective, cfg.time.t_end});
  return e;
}

Simulation::Simulation(const config::Config& cfg, int threads) : cfg_(cfg), grid_(make_grid(cfg)), f_(grid_) {
  for (const auto& c : cfg.capsules)
    if (c.viscosity_ratio != 1.0)
      throw UnsupportedError(fmt::format(
          "viscosity_ratio = {}: capsules with an inner viscosity different from the outer one need the "
          "indicator field, which is not in this build (the fluid's variable-viscosity solver is)",
          c.viscosity_ratio));
  std::size_t largest = 0;
  for (const auto& c : cfg.capsules) {
    capsules_.push_back(make_capsule(c));
    largest = std::max(largest, capsules_.back().x.size());
    marker_names_.push_back(fmt::format("capsule {} control point", capsules_.size() - 1));
  }
  values_.resize(largest);
  component_.resize(largest);
  make_lattices(grid_, lattice_);
  estimate_ = stable_time_step(cfg, capsules_);
  const double dt0 = cfg.time.dt.value_or(estimate_.dt);
  total_steps_ = std::max(1L, static_cast<long>(std::ceil(cfg.time.t_end / dt0 - 1e-9)));
  dt_ = cfg.time.t_end / static_cast<double>(total_steps_);
  const auto planning = cfg.solver.fft_planning == config::FftPlanning::measure ? fluid::Planning::measure : fluid::Planning::estimate;
  if (cfg.flow.Re > 0) {
    ns_ = std::make_unique<fluid::NavierStokes>(grid_, cfg.flow.Re, dt_, threads, planning);
    if (cfg.flow.initial == config::InitialFlow::rest) ns_->set_rest();
    else ns_->set_shear();
  } else {
    stokes_ = std::make_unique<fluid::StokesSolver>(grid_, fluid::StokesCoefficients{0.0, 1.0}, threads, planning);
    stokes_flow_ = fluid::FlowField(grid_);
    fluid::set_shear(grid_, stokes_flow_);
  }
  for (const auto& c : capsules_) {
    std::vector<subdivision::SurfaceJet> jets;
    c.stencils->evaluate(c.x, jets);
    initial_volume_.push_back(subdivision::integrate(*c.stencils, jets).volume);
  }
}

const fluid::FlowField& Simulation::flow() const { return ns_ ? ns_->flow() : stokes_flow_; }

void Simulation::spread_forces() {
  std::fill(f_.x.begin(), f_.x.end(), 0.0);
  std::fill(f_.y.begin(), f_.y.end(), 0.0);
  std::fill(f_.z.begin(), f_.z.end(), 0.0);
  double* target[3] = {f_.x.data(), f_.y.data() + grid_.plane(), f_.z.data()};  // y: skip the bottom wall level
  for (std::size_t c = 0; c < capsules_.size(); ++c) {
    Capsule& cap = capsules_[c];
    cap.forces->compute(cap.x, cap.F);
    values_.resize(cap.x.size());  // within the capacity reserved at set-up
    for (int d = 0; d < 3; ++d) {
      for (std::size_t i = 0; i < cap.x.size(); ++i) values_[i] = cap.F[i][d];
      ib::spread(lattice_[d], ib::Kernel::peskin4, cap.x, values_, target[d], marker_names_[c]);
    }
  }
}

void Simulation::interpolate_velocities() {
  const auto& u = flow().u;
  const double* source[3] = {u.x.data(), u.y.data() + grid_.plane(), u.z.data()};
  for (std::size_t c = 0; c < capsules_.size(); ++c) {
    Capsule& cap = capsules_[c];
    for (int d = 0; d < 3; ++d) {
      ib::interpolate(lattice_[d], ib::Kernel::peskin4, source[d], cap.x, component_, marker_names_[c]);
      for (std::size_t i = 0; i < cap.x.size(); ++i) cap.U[i][d] = component_[i];
    }
  }
}

void Simulation::step() {
  spread_forces();
  if (ns_) ns_->step(f_);
  else stokes_->solve(f_, stokes_flow_);
  interpolate_velocities();
  const double h = std::min({grid_.hx, grid_.hy, grid_.hz});
  for (std::size_t c = 0; c < capsules_.size(); ++c) {
    Capsule& cap = capsules_[c];
    for (std::size_t i = 0; i < cap.x.size(); ++i) {
      const Vec3 v = cap.has_previous_velocity ? 1.5 * cap.U[i] - 0.5 * cap.U_prev[i] : cap.U[i];
      const Vec3 dx = dt_ * v;
      const double moved = norm(dx);
      if (!std::isfinite(moved) || moved > 0.5 * h)
        throw NumericalError(fmt::format(
            "the run went unstable at step {} (t = {:.6g}): capsule {} control point {} moved {:.3g} a in one step "
            "(more than half a grid cell, {:.3g} a); reduce time.dt (now {:.3g}; the estimate was {:.3g})",
            steps_ + 1, t_, c, i, moved, 0.5 * h, dt_, estimate_.dt));
      cap.x[i] += dx;
    }
    std::swap(cap.U, cap.U_prev);
    cap.has_previous_velocity = true;
  }
  t_ = static_cast<double>(++steps_) * dt_;
}

fluid::FluidDiagnostics Simulation::fluid_diagnostics() const { return fluid::diagnose(grid_, flow(), t_); }

std::vector<CapsuleRow> Simulation::capsule_rows() const {
  std::vector<CapsuleRow> rows;
  for (const auto& c : capsules_) {
    c.stencils->evaluate(c.x, jets_);
    CapsuleRow r;
    r.shape = analysis::capsule_shape(*c.stencils, jets_);
    r.energy = c.forces->last_in_plane_energy() + c.forces->last_bending_energy();
    for (const auto& f : c.F) r.max_force = std::max(r.max_force, norm(f));
    rows.push_back(r);
  }
  return rows;
}

}  // namespace capsflow::sim
