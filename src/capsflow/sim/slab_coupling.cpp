#include "capsflow/sim/slab_coupling.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "capsflow/core/error.hpp"
#include "capsflow/core/mpi_session.hpp"
#include "capsflow/ib/kernels.hpp"

namespace capsflow::sim {
namespace {

// What the slab path does not do yet, named by its key; before any allocation.
MPI_Comm supported_on_slabs(const config::Config& cfg, MPI_Comm comm) {
  const int ranks = mpi_size(comm);
  auto refuse = [&](const std::string& what) {
    throw UnsupportedError(what + " is not yet supported on MPI slabs (" + std::to_string(ranks) +
                           " rank(s)); run it on one rank without mpirun");
  };
  if (cfg.flow.Re > 0) refuse("flow.Re = " + std::to_string(cfg.flow.Re) + " (Navier-Stokes)");
  for (std::size_t c = 0; c < cfg.capsules.size(); ++c)
    if (cfg.capsules[c].viscosity_ratio != 1.0)
      refuse("capsule[" + std::to_string(c) + "].viscosity_ratio = " + std::to_string(cfg.capsules[c].viscosity_ratio));
  if (cfg.ib.velocity_correction != config::VelocityCorrectionChoice::none)
    refuse("ib.velocity_correction other than \"none\"");
  if (cfg.flow.drive == config::DriveChoice::flow_rate) refuse("flow.drive = \"flow_rate\"");
  if (cfg.output.fields_every > 0) refuse("output.fields_every = " + std::to_string(cfg.output.fields_every) + " (fluid snapshots)");
  return comm;
}

}  // namespace

void SlabCoupling::check_supported(const config::Config& cfg, MPI_Comm comm) { (void)supported_on_slabs(cfg, comm); }

SlabCoupling::SlabCoupling(const config::Config& cfg, const fluid::Grid& grid, const fluid::BaseFlow& base,
                           MPI_Comm comm, int threads, fluid::Planning planning)
    : grid_(grid),
      comm_(comm),
      stokes_(grid, fluid::StokesCoefficients{0.0, 1.0}, supported_on_slabs(cfg, comm), threads, planning),
      force_(fluid::slab_vector(grid, stokes_.slab())),
      flow_(fluid::slab_flow(grid, stokes_.slab())) {
  const fluid::Slab& s = stokes_.slab();
  const int halo = static_cast<int>(std::ceil(ib::support_half_width(cfg.ib.kernel))) + 1;
  const fluid::Location at[3] = {fluid::Location::x_face, fluid::Location::y_face, fluid::Location::z_face};
  for (int d = 0; d < 3; ++d) halo_[d].emplace(grid, s, comm, at[d], halo, halo);
  // The laminar flow on this rank's levels, as fluid::set_laminar gives it on the whole grid.
  for (int l = 0; l < s.nj; ++l) {
    const double u = base.laminar_on_grid(grid, grid.y(fluid::Location::x_face, s.j0 + l));
    std::fill(flow_.u.x.begin() + static_cast<std::ptrdiff_t>(l * grid.plane()),
              flow_.u.x.begin() + static_cast<std::ptrdiff_t>((l + 1) * grid.plane()), u);
  }
}

// The lattices' levels in a slab field: the y-faces' lattice holds the interior faces, so its
// level j is the field's level j + 1.
std::array<ib::LevelWindow, 3> SlabCoupling::own_windows() const {
  const fluid::Slab& s = stokes_.slab();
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
  transfer.locate_and_spread(sets, names, forces, {force_.x.data(), force_.y.data(), force_.z.data()}, drive);
  // The rank that holds a marker's cell interpolates it: its halo holds the kernel's support.
  const fluid::Slab& s = stokes_.slab();
  mine_.resize(transfer.markers());
  std::size_t m = 0;
  for (const auto* set : sets)
    for (const Vec3& x : *set) {
      const int cell = std::clamp(static_cast<int>(std::floor((x.y + grid_.ly / 2) / grid_.hy)), 0, grid_.ny - 1);
      mine_[m++] = cell >= s.j0 && cell < s.j0 + s.nj ? 1 : 0;
    }
}

void SlabCoupling::restore_flow(const std::vector<double>& u, const std::vector<double>& v, const std::vector<double>& w,
                                const std::vector<double>& p) {
  const fluid::Slab& s = stokes_.slab();
  auto part = [&](const std::vector<double>& whole, fluid::Location l, fluid::RealArray& into, const char* name) {
    if (whole.empty()) return;
    if (whole.size() != grid_.size(l))
      throw IoError(std::string("checkpoint array ") + name + " has " + std::to_string(whole.size()) +
                    " values, this grid needs " + std::to_string(grid_.size(l)));
    const std::size_t first = grid_.plane() * static_cast<std::size_t>(s.j0);
    std::copy(whole.begin() + static_cast<std::ptrdiff_t>(first),
              whole.begin() + static_cast<std::ptrdiff_t>(first + into.size()), into.begin());
  };
  part(u, fluid::Location::x_face, flow_.u.x, "flow_u_x");
  part(v, fluid::Location::y_face, flow_.u.y, "flow_u_y");
  part(w, fluid::Location::z_face, flow_.u.z, "flow_u_z");
  part(p, fluid::Location::centre, flow_.p, "flow_p");
}

void SlabCoupling::solve(const fluid::BaseFlow& base) { stokes_.solve(force_, flow_, base); }

void SlabCoupling::interpolate(const ib::MarkerTransfer& transfer, const std::vector<std::vector<Vec3>*>& out) {
  const double start = MPI_Wtime();
  halo_[0]->fill(flow_.u.x, ghosted_[0]);
  halo_[1]->fill(flow_.u.y, ghosted_[1]);
  halo_[2]->fill(flow_.u.z, ghosted_[2]);
  transfer_seconds_ += MPI_Wtime() - start;
  // Markers of other ranks: -0.0, the identity of the sum below.
  std::size_t m = 0;
  for (auto* set : out)
    for (Vec3& U : *set)
      if (mine_[m++] == 0) U = Vec3{-0.0, -0.0, -0.0};
  // A kernel that reaches past the halo is an error on every rank, not a hang in the reduction.
  std::string reached_out;
  try {
    transfer.interpolate({ghosted_[0].data(), ghosted_[1].data(), ghosted_[2].data()}, halo_windows(), mine_, out);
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
