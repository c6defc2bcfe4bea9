#pragma once
// The fluid and the immersed-boundary transfer of a step on MPI slabs (issue #16): what
// sim::Simulation runs instead of the whole-grid fluid when it is given a communicator.
//
// Each rank holds its slab of the fluid (fluid/slab.hpp) and every capsule's control points, the
// same bits on every rank; each capsule's forces and corrections are computed by its owner and
// shared (sim/capsule_owners.hpp), the advance on every rank alike. The coupling of a step:
//   spread       every rank locates every marker and spreads onto its own levels
//                (ib::MarkerTransfer with level windows): each grid point gets the whole grid's
//                sum, in the same (capsule, marker) order;
//   solve        fluid::SlabStokesSolver (Stokes) or fluid::SlabNavierStokes (flow.Re > 0);
//   interpolate  the velocity's halo levels from their owners (fluid::SlabHalo, ceil(half width)
//                + 1 levels on each side), each marker interpolated by the rank that holds its
//                cell, and one MPI_Allreduce that gives every rank every marker's velocity. The
//                other ranks contribute -0.0, which adds nothing to any value (x + (-0) = x, also
//                for x = +-0, in any order), so each velocity is bitwise its owner's.
// So the capsules move bitwise as in the whole-grid run, for any number of ranks, when the FFT
// plans are the same (solver.fft_planning = "estimate"; measure may pick other plans per process).
//
// The fluid is Stokes (flow.Re = 0, fluid::SlabStokesSolver) or Navier-Stokes (fluid::SlabNavierStokes).
// Every velocity correction: smoothing (the sharpened field on the halo's levels) and full (the
// tangential forces spread, their halo, g_I interpolated by the owners and reduced).
// A viscosity contrast (viscosity_ratio != 1), in Stokes and Navier-Stokes flow: mu on this rank's
// levels with one halo level on each side, from the capsules' indicators (sim/indicator.hpp on
// slabs), and the variable-viscosity GMRES on slabs (fluid/viscosity.hpp), the whole grid's
// iterations bit for bit. Memory: the control points and the marker weights are on every rank.
#include <mpi.h>

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "capsflow/config/config.hpp"
#include "capsflow/core/vec3.hpp"
#include "capsflow/fluid/base_flow.hpp"
#include "capsflow/fluid/flow_rate_control.hpp"
#include "capsflow/fluid/grid.hpp"
#include "capsflow/fluid/slab.hpp"
#include "capsflow/fluid/slab_diagnostics.hpp"
#include "capsflow/fluid/slab_halo.hpp"
#include "capsflow/fluid/slab_navier_stokes.hpp"
#include "capsflow/fluid/slab_stokes.hpp"
#include "capsflow/fluid/viscosity.hpp"
#include "capsflow/ib/kernels.hpp"
#include "capsflow/ib/marker_transfer.hpp"
#include "capsflow/sim/marker_velocity.hpp"
#include "capsflow/io/checkpoint.hpp"

namespace capsflow::sim {

class SlabCoupling {
 public:
  // ConfigError for a grid that cannot be split over the ranks (for a driver that checks before it
  // creates anything; the constructor checks the same).
  static void check_supported(const config::Config& cfg, MPI_Comm comm);

  // Throws ConfigError for a grid that cannot be split. Collective.
  // `dt`, `implicitness`: of the Navier-Stokes steps (flow.Re > 0; unused in Stokes flow).
  SlabCoupling(const config::Config& cfg, const fluid::Grid& grid, const fluid::BaseFlow& base, MPI_Comm comm,
               int threads, fluid::Planning planning, double dt, double implicitness);

  const fluid::Slab& slab() const { return ns_ ? ns_->slab() : variable_ ? variable_->slab() : stokes_->slab(); }
  MPI_Comm communicator() const { return comm_; }
  // This rank's slab of the flow of the last solve (the laminar flow, or rest, before the first).
  const fluid::FlowField& flow() const { return ns_ ? ns_->flow() : flow_; }
  fluid::FlowField& flow() { return ns_ ? ns_->flow() : flow_; }
  // The Navier-Stokes state (flow.Re > 0), else nullptr.
  fluid::SlabNavierStokes* navier_stokes() { return ns_.get(); }
  const fluid::SlabNavierStokes* navier_stokes() const { return ns_.get(); }

  // f = drive + the membranes' forces on this rank's levels, at the markers `sets` (located here).
  void spread(ib::MarkerTransfer& transfer, const std::vector<const std::vector<Vec3>*>& sets,
              const std::vector<std::string>& names, const std::vector<const std::vector<Vec3>*>& forces,
              const std::array<double, 3>& drive);
  void solve(const fluid::BaseFlow& base);
  // A viscosity contrast (some viscosity_ratio != 1; Stokes or Navier-Stokes flow): whether this run has one, mu from
  // sum_c (lambda_c - 1) I_c on this rank's centre levels (its halo levels from the neighbours;
  // collective), and the solve with it (collective), which returns the GMRES report.
  bool variable_viscosity() const { return excess_halo_.has_value(); }
  void set_viscosity(const fluid::RealArray& excess);
  fluid::KrylovReport solve_variable();
  // mu at the centres of this rank's levels and one halo level on each side (the layout of
  // FieldSampler::sample_slab), or nullptr without a viscosity contrast.
  const fluid::RealArray* viscosity_centres() const { return variable_viscosity() ? &mu_.centre : nullptr; }
  // flow.drive = "flow_rate": after solve(), the pressure-gradient change dG that brings the flow
  // rate back to `target`, added to this rank's levels as fluid::FlowRateControl::correct does on the
  // whole grid (bitwise the same: the flow rate is fluid::SlabFlowRate's). Returns dG. Collective.
  double hold_flow_rate(const fluid::FlowRateControl& control, double target);
  // ib.velocity_correction = "full": g_I = J S (P_t F)(X_I) at every marker on every rank, from the
  // markers' tangential forces spread onto this rank's levels, the halo and the owners'
  // interpolation, as in spread() and interpolate() (sim/marker_velocity.hpp). Collective.
  void spread_tangential(const ib::MarkerTransfer& transfer, const std::vector<std::vector<Vec3>>& normals,
                         const std::vector<const std::vector<Vec3>*>& forces);
  // "full": U_I += the kink term from g_I (ib::add_kink_term), on every rank alike; else nothing.
  void add_kink_terms(const std::vector<std::vector<Vec3>>& normals, const std::vector<double>& kink_viscosity,
                      const std::vector<std::vector<Vec3>*>& velocities) const;

  // Every marker's velocity on every rank, at the markers of the last spread. Collective.
  void interpolate(const ib::MarkerTransfer& transfer, const std::vector<std::vector<Vec3>*>& out,
                   const fluid::BaseFlow& base);

  // A field of the flow (or of the Navier-Stokes advection history) from a checkpoint's array: the
  // whole field (this rank's levels of it), this rank's slab (the in-memory state for retries), its
  // own levels (what share_fields scattered; the top y-face copy then comes from refresh_top_face),
  // or nothing (left as it is). IoError naming the array for other sizes.
  static void restore_part(const fluid::Grid& g, const fluid::Slab& s, fluid::Location l, const std::vector<double>& from,
                           fluid::RealArray& into, const std::string& name);
  // After the flow's own levels were restored: the top y-face copied from the next rank. Collective.
  void refresh_top_face();
  // Whether a checkpoint array is a field of the fluid state (flow_*, ns_advection_*), and where.
  static std::optional<fluid::Location> field_location(const std::string& name);
  // For a restore on every rank from rank 0's checkpoint `whole` (nullptr on the other ranks):
  // each rank's own levels of its fields into `light`, whose field arrays came empty (the broadcast
  // of rank 0's checkpoint without them: a rank never holds the whole fluid). Collective.
  void share_fields(const io::Checkpoint* whole, io::Checkpoint& light) const;

  // Seconds this rank spent in the fluid's all-to-alls and halo faces, and in the transfer's halos
  // and reduction (waiting for the others included).
  double communication_seconds() const {
    return (ns_ ? ns_->communication_seconds() : variable_ ? variable_->communication_seconds()
                                                           : stokes_->communication_seconds()) +
           transfer_seconds_ + viscosity_seconds_;
  }

 private:
  std::array<ib::LevelWindow, 3> own_windows() const;
  std::array<ib::LevelWindow, 3> halo_windows() const;
  // Each marker's value interpolated by its owner from `read` (rows per `windows`), on every rank:
  // the halo check and the reduction of interpolate().
  void interpolate_owned(const ib::MarkerTransfer& transfer, const std::array<const double*, 3>& read,
                         const std::array<ib::LevelWindow, 3>& windows, const std::vector<std::vector<Vec3>*>& out);

  fluid::Grid grid_;
  MPI_Comm comm_;
  std::optional<fluid::SlabStokesSolver> stokes_;  // Stokes flow
  std::unique_ptr<fluid::SlabNavierStokes> ns_;    // or Navier-Stokes
  std::unique_ptr<fluid::VariableViscositySolver> variable_;  // or Stokes flow with a viscosity contrast
  fluid::ViscosityField mu_;                       // with a contrast: this rank's levels and a halo level each side
  std::optional<fluid::SlabHalo> excess_halo_;     // of sum_c (lambda_c - 1) I_c at the centres, 1 and 1
  fluid::RealArray excess_ghosted_;
  double viscosity_seconds_ = 0;
  fluid::StaggeredVector force_;
  ib::SpreadRecord spread_record_;  // what force_ holds since the last spread (only spreading writes it)
  fluid::FlowField flow_;                          // Stokes flow's
  std::optional<fluid::SlabFlowRate> flow_rate_;   // flow.drive = "flow_rate"
  std::array<std::optional<fluid::SlabHalo>, 3> halo_;  // of u, v, w
  std::array<fluid::RealArray, 3> ghosted_, sharpened_;
  bool smoothing_;         // ib.velocity_correction = "smoothing" (or "full", which includes it)
  bool full_;              // ib.velocity_correction = "full"
  ib::KernelSpec kernel_;
  fluid::StaggeredVector tangential_field_;            // "full": S (P_t F) on this rank's levels
  std::array<fluid::RealArray, 3> tangential_ghosted_;
  TangentialForces tangential_;                       // "full": per set P_t F and g_I
  double second_moment_;   // the kernel's beta (ib/kernels.hpp)
  std::vector<char> mine_;       // per marker: this rank interpolates it
  std::vector<double> sum_;      // every marker's velocity, for the reduction
  double transfer_seconds_ = 0;
};

}  // namespace capsflow::sim
