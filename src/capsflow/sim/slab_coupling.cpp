#include "capsflow/sim/slab_coupling.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "capsflow/core/error.hpp"
#include "capsflow/core/mpi_session.hpp"
#include "capsflow/fluid/operators.hpp"
#include "capsflow/ib/kernels.hpp"
#include "capsflow/ib/velocity_correction.hpp"
#include "capsflow/sim/capsule_loop.hpp"
#include "capsflow/sim/viscosity_contrast.hpp"

namespace capsflow::sim {
namespace {

// The split of the grid over the ranks, checked before any allocation.
MPI_Comm supported_on_slabs(const config::Config& cfg, MPI_Comm comm) {
  const int ranks = mpi_size(comm);
  // (fluid::Slab::of checks it again; here so that a driver learns it first.)
  const auto& n = cfg.grid.cells;
  fluid::Slab::check_split(static_cast<int>(n[1]), static_cast<std::size_t>(n[0]) * static_cast<std::size_t>(n[2] / 2 + 1),
                           ranks);
  return comm;
}

}  // namespace

void SlabCoupling::check_supported(const config::Config& cfg, MPI_Comm comm) { (void)supported_on_slabs(cfg, comm); }

SlabCoupling::SlabCoupling(const config::Config& cfg, const fluid::Grid& grid, const fluid::BaseFlow& base,
                           MPI_Comm comm, int threads, fluid::Planning planning, double dt, double implicitness)
    : grid_(grid),
      comm_(supported_on_slabs(cfg, comm)),
      smoothing_(cfg.ib.velocity_correction != config::VelocityCorrectionChoice::none),
      full_(cfg.ib.velocity_correction == config::VelocityCorrectionChoice::full),
      kernel_(ib::kernel_spec(cfg.ib.kernel)),
      second_moment_(kernel_.second_moment) {
  const bool contrast = viscosity_contrast(cfg).any();
  const fluid::KrylovOptions krylov = krylov_options(cfg);
  const double mu0 = viscosity_contrast(cfg).mu0();
  if (cfg.flow.Re > 0) {
    ns_ = std::make_unique<fluid::SlabNavierStokes>(grid, cfg.flow.Re, dt, comm, threads, planning, implicitness, base);
    if (cfg.flow.initial == config::InitialFlow::rest) ns_->set_rest();
    if (contrast) ns_->enable_variable_viscosity(mu0, krylov);
  } else if (contrast) {
    variable_ = std::make_unique<fluid::VariableViscositySolver>(grid, 0.0, 1.0, mu0, krylov, comm, threads, planning, base);
    flow_ = fluid::slab_flow(grid, variable_->slab());
    fluid::set_laminar(grid, variable_->slab(), base, flow_);
  } else {
    stokes_.emplace(grid, fluid::StokesCoefficients{0.0, 1.0}, comm, threads, planning);
    flow_ = fluid::slab_flow(grid, stokes_->slab());
    fluid::set_laminar(grid, stokes_->slab(), base, flow_);  // the flow before the first solve
  }
  const fluid::Slab& s = slab();
  if (contrast) {  // mu in the layout the GMRES reads: this rank's levels and a halo level each side
    const fluid::VariableViscositySolver& v = ns_ ? *ns_->variable() : *variable_;
    mu_ = fluid::ViscosityField(grid, v.centre_levels());
    excess_halo_.emplace(grid, s, comm, fluid::Location::centre, 1, 1);
  }
  if (cfg.flow.drive == config::DriveChoice::flow_rate) flow_rate_.emplace(grid, s, comm);
  force_ = fluid::slab_vector(grid, s);
  if (full_) tangential_field_ = fluid::slab_vector(grid, s);
  const int halo = static_cast<int>(std::ceil(ib::support_half_width(cfg.ib.kernel))) + 1;
  const fluid::Location at[3] = {fluid::Location::x_face, fluid::Location::y_face, fluid::Location::z_face};
  for (int d = 0; d < 3; ++d) halo_[d].emplace(grid, s, comm, at[d], halo, halo);
}

// The lattices' levels in a slab field: the y-faces' lattice holds the interior faces, so its
// level j is the field's level j + 1.
std::array<ib::LevelWindow, 3> SlabCoupling::own_windows() const {
  const fluid::Slab& s = slab();
  return {ib::LevelWindow{s.j0, s.nj}, ib::LevelWindow{s.j0 - 1, s.nj}, ib::LevelWindow{s.j0, s.nj}};
}

std::array<ib::LevelWindow, 3> SlabCoupling::halo_windows() const {
  return {ib::LevelWindow{halo_[0]->first(), halo_[0]->levels()}, ib::LevelWindow{halo_[1]->first() - 1, halo_[1]->levels()},
          ib::LevelWindow{halo_[2]->first(), halo_[2]->levels()}};
}

void SlabCoupling::spread(ib::MarkerTransfer& transfer, const std::vector<const std::vector<Vec3>*>& sets,
                          const std::vector<std::string>& names, const std::vector<const std::vector<Vec3>*>& forces,
                          const std::array<double, 3>& drive) {
  transfer.restrict_spreading_to(own_windows());  // own levels only: not the copy of the face above
  // Markers farther than the kernel's reach (plus a cell) from this rank's levels add nothing to
  // them and are interpolated by another rank: their y weights only (the wall check).
  transfer.restrict_locating_to_levels(-0.5 * grid_.ly, grid_.hy, slab().j0, slab().nj);
  transfer.locate_and_spread(sets, names, forces, {force_.x.data(), force_.y.data(), force_.z.data()}, drive,
                             &spread_record_);
  // The rank that holds a marker's cell interpolates it: its halo holds the kernel's support.
  const fluid::Slab& s = slab();
  mine_.resize(transfer.markers());
  std::size_t m = 0;
  for (const auto* set : sets)
    for (const Vec3& x : *set) {
      const int cell = std::clamp(static_cast<int>(std::floor((x.y + grid_.ly / 2) / grid_.hy)), 0, grid_.ny - 1);
      mine_[m++] = cell >= s.j0 && cell < s.j0 + s.nj ? 1 : 0;
    }
}

void SlabCoupling::restore_part(const fluid::Grid& g, const fluid::Slab& s, fluid::Location l, const std::vector<double>& from,
                                fluid::RealArray& into, const std::string& name) {
  if (from.empty()) return;
  if (from.size() != g.size(l) && from.size() <= into.size() && from.size() % g.plane() == 0) {
    std::copy(from.begin(), from.end(), into.begin());  // this rank's part: its own levels, or its slab
    return;
  }
  if (from.size() != g.size(l))
    throw IoError("checkpoint array " + name + " has " + std::to_string(from.size()) + " values, this grid needs " +
                  std::to_string(g.size(l)) + " (or this rank's " + std::to_string(into.size()) + ")");
  const std::size_t first = g.plane() * static_cast<std::size_t>(s.j0);
  std::copy(from.begin() + static_cast<std::ptrdiff_t>(first),
            from.begin() + static_cast<std::ptrdiff_t>(first + into.size()), into.begin());
}

std::optional<fluid::Location> SlabCoupling::field_location(const std::string& name) {
  using fluid::Location;
  if (name == "flow_u_x" || name == "ns_advection_x") return Location::x_face;
  if (name == "flow_u_y" || name == "ns_advection_y") return Location::y_face;
  if (name == "flow_u_z" || name == "ns_advection_z") return Location::z_face;
  if (name == "flow_p") return Location::centre;
  return std::nullopt;
}

void SlabCoupling::share_fields(const io::Checkpoint* whole, io::Checkpoint& light) const {
  const fluid::Slab& s = slab();
  MPI_Datatype plane = MPI_DATATYPE_NULL;
  mpi_check(MPI_Type_contiguous(static_cast<int>(grid_.plane()), MPI_DOUBLE, &plane), "MPI_Type_contiguous (plane)");
  mpi_check(MPI_Type_commit(&plane), "MPI_Type_commit (plane)");
  for (std::size_t a = 0; a < light.arrays.size(); ++a) {
    auto& [name, values] = light.arrays[a];
    const auto l = field_location(name);
    if (!l) continue;
    // 1: rank 0 has the whole field, 0: none (left as it is), -1: a field of another size (an
    // IoError on every rank, before anything is scattered).
    int present = 0;
    if (whole != nullptr && !whole->arrays.at(a).second.empty())
      present = whole->arrays[a].second.size() == grid_.size(*l) ? 1 : -1;
    mpi_check(MPI_Bcast(&present, 1, MPI_INT, 0, comm_), "MPI_Bcast (checkpoint field)");
    if (present == 0) continue;
    if (present < 0) {
      MPI_Type_free(&plane);
      throw IoError("checkpoint array " + name + " does not hold a whole field of this grid (" +
                    std::to_string(grid_.size(*l)) + " values)");
    }
    // Each rank's own levels: its cells', the top wall's y-face with the rank whose cells reach it.
    std::vector<int> counts(static_cast<std::size_t>(s.ranks)), offsets(static_cast<std::size_t>(s.ranks));
    for (int q = 0; q < s.ranks; ++q) {
      const ItemRange cells = s.levels_of(grid_, q);
      const bool top = *l == fluid::Location::y_face && cells.begin < cells.end && cells.end == grid_.ny;
      counts[q] = cells.end - cells.begin + (top ? 1 : 0);
      offsets[q] = cells.begin;
    }
    const bool root = whole != nullptr;  // rank 0 restores from the whole array itself
    if (!root) values.resize(static_cast<std::size_t>(counts[s.rank]) * grid_.plane());
    const double* from = root ? whole->arrays[a].second.data() : nullptr;
    mpi_check(MPI_Scatterv(from, counts.data(), offsets.data(), plane, root ? MPI_IN_PLACE : values.data(), counts[s.rank],
                           plane, 0, comm_),
              "MPI_Scatterv (checkpoint field)");
  }
  MPI_Type_free(&plane);
}

void SlabCoupling::refresh_top_face() {
  if (ns_) ns_->stokes().exchange_top_face(ns_->flow().u);
  else if (stokes_) stokes_->exchange_top_face(flow_.u);
  else fluid::exchange_top_face(grid_, slab(), comm_, flow_.u.y);
}

void SlabCoupling::spread_tangential(const ib::MarkerTransfer& transfer, const std::vector<std::vector<Vec3>>& normals,
                                     const std::vector<const std::vector<Vec3>*>& forces) {
  if (!full_) return;
  tangential_.project(forces, normals);
  // S (P_t F) on this rank's levels from zero (the spreading windows of spread() still hold).
  auto& t = tangential_field_;
  const std::array<double, 3> zero{0.0, 0.0, 0.0};
  transfer.spread(tangential_.tangential_sets, {t.x.data(), t.y.data(), t.z.data()}, &zero);
  const double start = MPI_Wtime();
  halo_[0]->fill(t.x, tangential_ghosted_[0]);
  halo_[1]->fill(t.y, tangential_ghosted_[1]);
  halo_[2]->fill(t.z, tangential_ghosted_[2]);
  transfer_seconds_ += MPI_Wtime() - start;
  interpolate_owned(transfer, {tangential_ghosted_[0].data(), tangential_ghosted_[1].data(), tangential_ghosted_[2].data()},
                    halo_windows(), tangential_.g_sets);
}

void SlabCoupling::add_kink_terms(const std::vector<std::vector<Vec3>>& normals, const std::vector<double>& kink_viscosity,
                                  const std::vector<std::vector<Vec3>*>& velocities) const {
  if (!full_) return;
  const std::array<double, 3> spacing{grid_.hx, grid_.hy, grid_.hz};
  for_each_capsule(static_cast<int>(velocities.size()), [&](int c) {  // as MarkerVelocity::interpolate
    ib::add_kink_term(kernel_.kink_coefficient, spacing, kink_viscosity[c], normals[c], tangential_.g[c], *velocities[c]);
  });
}

void SlabCoupling::solve(const fluid::BaseFlow& base) {
  if (variable_viscosity()) throw std::logic_error("SlabCoupling::solve with a viscosity contrast: solve_variable");
  if (ns_) ns_->step(force_);
  else stokes_->solve(force_, flow_, base);
}

// mu = 1 + excess (sim/simulation.cpp), averaged to the edges as on the whole grid: the excess of
// the level below and above this rank's come from their ranks.
void SlabCoupling::set_viscosity(const fluid::RealArray& excess) {
  const double start = MPI_Wtime();
  excess_halo_->fill(excess, excess_ghosted_);
  viscosity_seconds_ += MPI_Wtime() - start;
  const fluid::Slab& s = slab();
  if (s.nj == 0) return;
  mu_.assign_indicator(grid_, excess_ghosted_, 2.0, fluid::LevelSpan::slab_viscosity(s, excess_halo_->first()));
}

fluid::KrylovReport SlabCoupling::solve_variable() {
  return ns_ ? ns_->step(force_, mu_) : variable_->solve(mu_, force_, flow_);
}

double SlabCoupling::hold_flow_rate(const fluid::FlowRateControl& control, double target) {
  if (!flow_rate_) throw std::logic_error("SlabCoupling::hold_flow_rate without flow.drive = \"flow_rate\"");
  fluid::StaggeredVector& u = flow().u;
  const double dG = control.drive_change(flow_rate_->of(u), target);
  const fluid::Slab& s = slab();
  control.add_response(u.x, s.j0, s.nj, dG);
  return dG;
}

void SlabCoupling::interpolate(const ib::MarkerTransfer& transfer, const std::vector<std::vector<Vec3>*>& out,
                               const fluid::BaseFlow& base) {
  const double start = MPI_Wtime();
  const fluid::StaggeredVector& u = flow().u;
  halo_[0]->fill(u.x, ghosted_[0]);
  halo_[1]->fill(u.y, ghosted_[1]);
  halo_[2]->fill(u.z, ghosted_[2]);
  transfer_seconds_ += MPI_Wtime() - start;
  // ib.velocity_correction = "smoothing": J of the sharpened field (sim/marker_velocity.hpp), on the
  // halo's levels whose neighbours it holds (two levels around the slab: what the kernels read).
  std::array<const double*, 3> read{ghosted_[0].data(), ghosted_[1].data(), ghosted_[2].data()};
  std::array<ib::LevelWindow, 3> windows = halo_windows();
  if (smoothing_) {
    const fluid::Location at[3] = {fluid::Location::x_face, fluid::Location::y_face, fluid::Location::z_face};
    const double wall_bottom[3] = {base.u_bottom(grid_.ly), 0.0, 0.0}, wall_top[3] = {base.u_top(grid_.ly), 0.0, 0.0};
    for (int d = 0; d < 3; ++d) {
      const ItemRange valid = fluid::sharpen_levels(grid_, at[d], ghosted_[d], halo_[d]->first(), halo_[d]->levels(),
                                                    wall_bottom[d], wall_top[d], second_moment_, sharpened_[d]);
      // Only the valid rows: a kernel that reached beyond them is the halo error below.
      read[d] = sharpened_[d].data() + static_cast<std::size_t>(valid.begin - halo_[d]->first()) * grid_.plane();
      windows[d] = {valid.begin - (d == 1 ? 1 : 0), valid.end - valid.begin};  // the y-faces' lattice: level j = face j + 1
    }
  }
  interpolate_owned(transfer, read, windows, out);
}

void SlabCoupling::interpolate_owned(const ib::MarkerTransfer& transfer, const std::array<const double*, 3>& read,
                                     const std::array<ib::LevelWindow, 3>& windows,
                                     const std::vector<std::vector<Vec3>*>& out) {
  // Markers of other ranks: -0.0, the identity of the sum below.
  std::size_t m = 0;
  for (auto* set : out)
    for (Vec3& U : *set)
      if (mine_[m++] == 0) U = Vec3{-0.0, -0.0, -0.0};
  // A kernel that reaches past the halo is an error on every rank, not a hang in the reduction.
  std::string reached_out;
  try {
    transfer.interpolate(read, windows, mine_, out);
  } catch (const NumericalError& e) {
    reached_out = e.what();
  }
  int ok = reached_out.empty() ? 1 : 0;
  mpi_check(MPI_Allreduce(MPI_IN_PLACE, &ok, 1, MPI_INT, MPI_MIN, comm_), "MPI_Allreduce (interpolation check)");
  if (ok == 0)
    throw NumericalError(reached_out.empty() ? std::string("on another rank, a marker's kernel reached past that rank's halo")
                                             : reached_out);
  sum_.resize(3 * mine_.size());
  m = 0;
  for (const auto* set : out)
    for (const Vec3& U : *set) {
      sum_[m++] = U.x;
      sum_[m++] = U.y;
      sum_[m++] = U.z;
    }
  const double reduce = MPI_Wtime();
  mpi_check(MPI_Allreduce(MPI_IN_PLACE, sum_.data(), static_cast<int>(sum_.size()), MPI_DOUBLE, MPI_SUM, comm_),
            "MPI_Allreduce (marker velocities)");
  transfer_seconds_ += MPI_Wtime() - reduce;
  m = 0;
  for (auto* set : out)
    for (Vec3& U : *set) {
      U = Vec3{sum_[m], sum_[m + 1], sum_[m + 2]};
      m += 3;
    }
}

}  // namespace capsflow::sim
