#pragma once
// The fluid and the immersed-boundary transfer of a step on MPI slabs (issue #16): what
// sim::Simulation runs instead of the whole-grid fluid when it is given a communicator.
//
// Each rank holds its slab of the fluid (fluid/slab.hpp) and every capsule: the membrane forces,
// the contact corrections and the advance are computed on every rank, identically (same input and
// thread count, same bits). The coupling of a step:
//   spread       every rank locates every marker and spreads onto its own levels
//                (ib::MarkerTransfer with level windows): each grid point gets the whole grid's
//                sum, in the same (capsule, marker) order;
//   solve        fluid::SlabStokesSolver;
//   interpolate  the velocity's halo levels from their owners (fluid::SlabHalo, ceil(half width)
//                + 1 levels on each side), each marker interpolated by the rank that holds its
//                cell, and one MPI_Allreduce that gives every rank every marker's velocity. The
//                other ranks contribute -0.0, which adds nothing to any value (x + (-0) = x, also
//                for x = +-0, in any order), so each velocity is bitwise its owner's.
// So the capsules move bitwise as in the whole-grid run, for any number of ranks, when the FFT
// plans are the same (solver.fft_planning = "estimate"; measure may pick other plans per process).
//
// Not on slabs yet (UnsupportedError naming the key, before anything is allocated): Navier-Stokes
// (flow.Re > 0), a viscosity contrast (viscosity_ratio != 1), ib.velocity_correction other than
// none, flow.drive = "flow_rate". Memory: the capsules and the marker weights are on every rank.
#include <mpi.h>

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "capsflow/config/config.hpp"
#include "capsflow/core/vec3.hpp"
#include "capsflow/fluid/base_flow.hpp"
#include "capsflow/fluid/grid.hpp"
#include "capsflow/fluid/slab.hpp"
#include "capsflow/fluid/slab_halo.hpp"
#include "capsflow/fluid/slab_stokes.hpp"
#include "capsflow/ib/marker_transfer.hpp"

namespace capsflow::sim {

class SlabCoupling {
 public:
  // UnsupportedError naming the key of what slabs do not do yet (for a driver that checks before it
  // creates anything; the constructor checks the same).
  static void check_supported(const config::Config& cfg, MPI_Comm comm);

  // Throws UnsupportedError for what is not on slabs yet (above), ConfigError for a grid that
  // cannot be split. Collective.
  SlabCoupling(const config::Config& cfg, const fluid::Grid& grid, const fluid::BaseFlow& base, MPI_Comm comm,
               int threads, fluid::Planning planning);

  const fluid::Slab& slab() const { return stokes_.slab(); }
  MPI_Comm communicator() const { return comm_; }
  // This rank's slab of the flow of the last solve (the laminar flow before the first).
  const fluid::FlowField& flow() const { return flow_; }

  // f = drive + the membranes' forces on this rank's levels, at the markers `sets` (located here).
  void spread(ib::MarkerTransfer& transfer, const std::vector<const std::vector<Vec3>*>& sets,
              const std::vector<std::string>& names, const std::vector<const std::vector<Vec3>*>& forces,
              const std::array<double, 3>& drive);
  void solve(const fluid::BaseFlow& base);
  // Every marker's velocity on every rank, at the markers of the last spread. Collective.
  void interpolate(const ib::MarkerTransfer& transfer, const std::vector<std::vector<Vec3>*>& out);

  // The flow from a checkpoint's whole fields (this rank's levels of them); empty arrays (the
  // checkpoint another rank than 0 keeps for retries: sim::Simulation::save_state_into) leave it.
  // The Stokes flow is recomputed in every step, so it is output, not state. IoError for other sizes.
  void restore_flow(const std::vector<double>& u, const std::vector<double>& v, const std::vector<double>& w,
                    const std::vector<double>& p);

  // Seconds this rank spent in the fluid's all-to-alls and halo faces, and in the transfer's halos
  // and reduction (waiting for the others included).
  double communication_seconds() const { return stokes_.communication_seconds() + transfer_seconds_; }

 private:
  std::array<ib::LevelWindow, 3> own_windows() const;
  std::array<ib::LevelWindow, 3> halo_windows() const;

  fluid::Grid grid_;
  MPI_Comm comm_;
  fluid::SlabStokesSolver stokes_;
  fluid::StaggeredVector force_;
  fluid::FlowField flow_;
  std::array<std::optional<fluid::SlabHalo>, 3> halo_;  // of u, v, w
  std::array<fluid::RealArray, 3> ghosted_;
  std::vector<char> mine_;       // per marker: this rank interpolates it
  std::vector<double> sum_;      // every marker's velocity, for the reduction
  double transfer_seconds_ = 0;
};

}  // namespace capsflow::sim
