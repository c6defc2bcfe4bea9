#pragma once
// The coupled simulation (the paper's front tracking): capsules in the
// wall-bounded channel (shear, Poiseuille or both: fluid/base_flow.hpp), coupled
// by the immersed boundary.
//
// One step (explicit, second order for Stokes flow):
//   1. membrane forces F_I at the control points X^n of every capsule, plus the
//      short-range repulsion between membranes and from the walls (sim/repulsion.hpp);
//   2. spread F onto the three face grids (ib::spread), on top of the base flow's
//      pressure gradient, a uniform force G e_x (fluid::set_drive);
//   2b. when a capsule has viscosity ratio lambda != 1: the viscosity
//       mu = 1 + sum_c (lambda_c - 1) I_c from the indicators of the surfaces
//       X^n (sim/indicator.hpp; each I_c clipped to [0, 1], see simulation.cpp);
//   3. fluid: one steady Stokes solve (Re = 0) or one Navier-Stokes step (Re > 0),
//      with mu by preconditioned GMRES (fluid/viscosity.hpp) when 2b applies; with
//      flow.drive = "flow_rate", the pressure gradient corrected so that the flow rate
//      stays at the laminar one (fluid/flow_rate_control.hpp);
//   4. interpolate the velocity at the control points, U^n;
//   5. X^{n+1} = X^n + dt (3/2 U^n - 1/2 U^{n-1})  (Adams-Bashforth 2; Euler on the first step);
//   6. the separation: membranes closer than correction.min_gap, and control points too close to
//      a wall's kernel layer, are moved apart (sim/separation.hpp);
//   7. the volume correction: each capsule's control points moved along dV/dx until its volume is
//      the initial one again, to second order (sim/volume_correction.hpp).
// Files: set-up and the step in simulation.cpp, the diagnostics behind capsules.csv in
// capsule_rows.cpp, the state as a checkpoint in simulation_state.cpp; the run loop around it
// in driver/run_loop.hpp.
// The control points are the Lagrangian markers (docs/method.md §10). A step
// that produces a non-finite membrane force or velocity, moves a marker more
// than half a grid cell, or changes a capsule's volume by more than
// time.max_volume_change, stops the run with a NumericalError saying what,
// where (capsule, vertex) and when (step, time).
#include <exception>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "capsflow/analysis/taylor_deformation.hpp"
#include "capsflow/config/config.hpp"
#include "capsflow/fluid/base_flow.hpp"
#include "capsflow/fluid/diagnostics.hpp"
#include "capsflow/fluid/flow_rate_control.hpp"
#include "capsflow/fluid/navier_stokes.hpp"
#include "capsflow/fluid/stokes.hpp"
#include "capsflow/ib/lattice.hpp"
#include "capsflow/ib/marker_transfer.hpp"
#include "capsflow/io/checkpoint.hpp"
#include "capsflow/io/field_series.hpp"
#include "capsflow/sim/field_sampling.hpp"
#include "capsflow/fluid/viscosity.hpp"
#include "capsflow/sim/capsule.hpp"
#include "capsflow/sim/capsule_owners.hpp"
#include "capsflow/sim/indicator.hpp"
#include "capsflow/sim/repulsion.hpp"
#include "capsflow/sim/followers.hpp"
#include "capsflow/sim/separation.hpp"
#include "capsflow/sim/slab_coupling.hpp"
#include "capsflow/sim/marker_velocity.hpp"
#include "capsflow/sim/volume_correction.hpp"

namespace capsflow::sim {

// The default time step: the smallest of
//   Ca h            (in-plane elasticity: relaxation time mu h / G_s),
//   h^3 / kappa_B   (bending: mu h^3 / kappa_B),
//   0.25 h / U      (a marker at the base flow's largest speed U, Ly/2 in shear,
//                    moves h/4 per step; also the advective limit of Navier-Stokes),
//   2 range / strength (the contact repulsion's stiffness, sim/repulsion.hpp;
//                    only when repulsion.strength > 0),
// with h the smallest grid spacing, then shortened so that t_end is a whole
// number of steps. The immersed boundary filters membrane modes finer than
// the grid, so h, not the mesh edge, sets the limits. The factors were set by
// experiment: at 32^3 and 64^3 with 1280 and 5120 elements, runs stay stable
// at twice the elastic and bending limits (docs/coupling.md).
// Viscosity ratio lambda: a membrane mode of wavelength ~h relaxes on the time
// (1 + lambda)/2 mu h / G_s (both fluids resist it), so for lambda < 1 the
// elastic and bending limits shrink by (1 + lambda)/2; for lambda > 1 they are
// kept as at lambda = 1 (longer limits would be allowed; we stay conservative).
struct StepEstimate {
  double dt, elastic, bending, advective, repulsion, dx;
};
StepEstimate stable_time_step(const config::Config& cfg);

// The base flow the configuration's [flow] section describes (flow.base and its keys).
fluid::BaseFlow base_flow(const config::Config& cfg);

// The Navier-Stokes viscous implicitness (1/2 Crank-Nicolson, 1 backward Euler) that
// solver.viscous_scheme gives at time step dt (fluid/navier_stokes.hpp).
double viscous_implicitness(const config::Config& cfg, double dt);

// One row of capsules.csv (docs/output.md).
struct CapsuleRow {
  analysis::CapsuleShape shape;
  double energy = 0;         // membrane energy [mu shear rate a^3]
  double max_force = 0;      // max |F_I| [mu shear rate a^2]
  double phase = 0;          // tank-treading marker angle about the centroid in the x-y plane, unwrapped [rad]
  double max_curvature = 0;  // max |kappa_m| over the quadrature points [1/a]
  double max_tension = 0;    // largest principal tension over the quadrature points [G_s]
  double min_angle = 0;      // smallest angle of the control-mesh triangles [rad]
  double max_area_ratio = 0; // largest local area dilation J / Jbar at the quadrature points [1]
  double contact_force = 0;  // total |repulsive force| from other membranes and the walls [mu shear rate a^2]
  double volume_shift = 0;   // cumulative rms control-point displacement of the volume correction [a]
  double contact_shift = 0;  // |cumulative centroid displacement| imposed by the separation [a]
};

class Simulation {
 public:
  // `dt`: the time step to use instead of the estimate (a resumed run keeps
  // the step of the run it continues, whatever t_end now is).
  // `comm`: run the fluid on MPI slabs of this communicator's ranks (sim/slab_coupling.hpp says
  // what that supports yet); MPI_COMM_NULL, the default: the whole grid in this process. `role`:
  // whether every rank makes every call (in_step) or rank 0 makes them and the others follow
  // (leader, sim/followers.hpp; the followers build theirs in follow_rank_zero).
  Simulation(const config::Config& cfg, int threads, std::optional<double> dt = std::nullopt,
             MPI_Comm comm = MPI_COMM_NULL, RankRole role = RankRole::in_step);
  ~Simulation();  // a leader ends its followers' Simulation
  Simulation(Simulation&&) = default;  // the moved-from one no longer leads (Leading)
  Simulation& operator=(Simulation&&) = delete;  // (would drop a leading Simulation without ending it)

  // Everything a run needs to continue bit for bit: time, step, control
  // points and their previous velocities, the fluid state (velocity,
  // pressure, advection history) and the Krylov counters.
  io::Checkpoint save_state(const std::string& fingerprint) const;
  // Restores a saved state into a simulation built from the same
  // configuration; IoError if the arrays do not fit it.
  void restore_state(const io::Checkpoint& c);
  // Starts this simulation, built from a configuration that may differ from
  // the one that wrote `c` (another time step, other corrections, contact
  // settings or moduli), from the state in `c`: a branch of a run
  // (`capsflow run --from`). The state must fit: as many capsules with the
  // same control meshes, the same grid, Navier-Stokes state exactly when
  // Re > 0, and a checkpoint time that is a whole number of this run's steps
  // before t_end. With the same time step this is restore_state (the exact
  // continuation); with another one the multistep histories (the
  // Adams-Bashforth velocities U^{n-1}, the advection of the last step) are
  // dropped, so the first step is Euler as at the start of a run.
  // ConfigError naming `source`, what differs and the key to change, else.
  void start_from(const io::Checkpoint& c, const std::string& source);

  // One step of dt: substeps() sub-steps of dt / substeps() each (one, unless an instability
  // was met: retry_finer). Time and step count advance by dt and one, whatever the sub-steps.
  void step();

  // Recovery from an instability (time.on_instability = "substep"). A step that goes unstable
  // (a marker moving more than half a grid cell, a non-finite force, the volume guard) is an
  // explicit method's step beyond the stability limit of a cell whose mesh has locally stiffened
  // (docs/suspension.md): back to `snapshot` (save_state of this run, taken after its last
  // output), the run takes twice the sub-steps it had there for time.substep_window, then halves
  // them again, window by window, back to one. false, with nothing changed, when recovery is off
  // or time.max_substeps would be passed: the caller then stops the run on the error.
  bool retry_finer(const io::Checkpoint& snapshot);
  int substeps() const { return substeps_; }
  long retries() const { return retries_; }
  int finest_retry() const { return retried_substeps_; }  // the sub-steps of the last retry
  // save_state into `c`, reusing its arrays when this run filled it before (no allocation).
  void save_state_into(io::Checkpoint& c, const std::string& fingerprint) const;
  // The state as RUN/checkpoint/step_<step>.h5 (io::write_checkpoint, keeping the newest `keep`).
  // On MPI slabs every rank writes its own levels of the fields into the one shared file, so no
  // rank gathers a whole grid; an error on any rank is thrown on every rank. Returns the file.
  std::filesystem::path write_checkpoint(const std::filesystem::path& run_dir, const std::string& fingerprint,
                                         int keep = 2) const;
  // Restores the newest intact checkpoint of RUN (io::read_latest_checkpoint), each rank of slabs
  // reading its own levels of the fields; IoError on every rank when none fits. Returns what was
  // read (the file, those passed over, the checkpoint's fingerprint, step and time) without its arrays.
  io::CheckpointRead restore_latest(const std::filesystem::path& run_dir);
  // The followers' side of those two calls in a led run (sim/followers.cpp).
  void follow_write_checkpoint() const;
  io::CheckpointRead follow_restore_latest();
  double time() const { return t_; }
  long steps() const { return steps_; }
  long total_steps() const { return total_steps_; }
  double dt() const { return dt_; }
  // Viscous implicitness of the Navier-Stokes steps (0 for Stokes flow).
  double implicitness() const {
    if (ns_) return ns_->implicitness();
    return slab_ && slab_->navier_stokes() ? slab_->navier_stokes()->implicitness() : 0.0;
  }
  const StepEstimate& estimate() const { return estimate_; }
  const std::vector<Capsule>& capsules() const { return capsules_; }
  const fluid::Grid& grid() const { return grid_; }
  // The MPI slab coupling, or nullptr for a whole-grid run. flow() is then this rank's slab.
  const SlabCoupling* slab() const { return slab_.get(); }
  // The base flow; with flow.drive = "flow_rate" its pressure gradient (drive) is the one of the
  // last step.
  const fluid::BaseFlow& base() const { return base_; }
  // The flow rate held with flow.drive = "flow_rate" (the laminar one), else none.
  std::optional<double> held_flow_rate() const;
  const fluid::FlowField& flow() const;

  fluid::FluidDiagnostics fluid_diagnostics() const;
  std::vector<CapsuleRow> capsule_rows() const;
  // On MPI slabs: writes the fluid snapshot of this step, RUN/fields/step_<step>.h5, every rank its
  // own levels of one shared file (sim/field_sampling.hpp, the viscosity mu included), and returns this rank's part (its shape and names for the XDMF series). Collective.
  io::FieldSnapshot write_field_snapshot(const std::filesystem::path& run_dir) const;
  void follow_write_field_snapshot() const;  // the followers' side of it in a led run
  // Volume of each capsule's limit surface at t = 0 [a^3].
  const std::vector<double>& initial_volumes() const { return initial_volume_; }

  // Variable viscosity (some capsule has lambda != 1): GMRES iterations of the last step's
  // solve, and the largest and mean over all steps so far (all 0 at lambda = 1 everywhere).
  bool variable_viscosity() const { return indicator_ != nullptr; }
  int last_krylov_iterations() const { return krylov_last_; }
  int max_krylov_iterations() const { return krylov_max_; }
  double mean_krylov_iterations() const { return steps_ > 0 ? static_cast<double>(krylov_total_) / steps_ : 0.0; }
  // The viscosity of the last step (mu = 1 everywhere before the first, or at lambda = 1); whole-grid
  // runs only (on slabs it is empty: slab()->viscosity_centres() holds this rank's levels).
  const fluid::ViscosityField& viscosity() const { return mu_; }
  const Repulsion& repulsion() const { return repulsion_; }
  const Separation& separation() const { return separation_; }
  // Which rank did each capsule's work in the last step (every capsule this process's without MPI).
  const CapsuleOwners& owners() const { return owners_; }

 private:
  CapsuleRow capsule_row(std::size_t k, std::vector<subdivision::SurfaceJet>& jets) const;  // of capsule k, evaluating into jets
  void compute_forces();
  void spread_forces();
  void check_membrane(std::size_t capsule) const;
  void build_viscosity();
  void solve_fluid();
  void interpolate_velocities();
  void advance_markers(double h);
  void sub_step(double h);
  void set_substeps(int m);    // and drop the multistep histories (the step length changed)
  void apply_substeps(int m);  // the step length of m sub-steps in the fluid solver only
  void restore_step_recovery(const io::Checkpoint& c);
  void restore_correction_records(const io::Checkpoint& c);
  void track_markers();

  config::Config cfg_;
  fluid::Grid grid_;
  fluid::BaseFlow base_;
  std::optional<fluid::FlowRateControl> flow_rate_control_;  // flow.drive = "flow_rate"
  double held_flow_rate_ = 0;
  std::unique_ptr<fluid::StokesSolver> stokes_;
  std::unique_ptr<SlabCoupling> slab_;  // instead of stokes_ and stokes_flow_ on MPI slabs
  void refuse_on_slabs(const char* what) const;  // UnsupportedError for what slabs do not do yet
  // Rank 0 of a led run: sends the followers the command of the call it makes (sim/followers.hpp).
  void command(Command c) const {
    if (leads_.on) send_command(slab_->communicator(), c);
  }
  // Whether this Simulation is rank 0 of a led run; a move hands it on.
  struct Leading {
    bool on = false;
    Leading() = default;
    Leading(Leading&& o) noexcept : on(std::exchange(o.on, false)) {}
    Leading& operator=(Leading&&) = delete;
  };
  Leading leads_;
  // How the fields go into a saved state: whole (gathered on rank 0 of slabs), each rank's own levels
  // (for the shared checkpoint file), or each rank's slab as it holds it (its state for retries).
  enum class FlowPart { whole, own_levels, slab };
  void save_state_impl(io::Checkpoint& c, const std::string& fingerprint, FlowPart how) const;
  void save_field(io::Checkpoint& c, std::vector<double>& values, const std::string& name, fluid::Location l,
                  const fluid::RealArray& part, FlowPart how) const;
  std::size_t own_levels(fluid::Location l) const;
  // The collective part of write_checkpoint, restore_latest and write_field_snapshot on slabs, the
  // arguments first sent from rank 0 in a led run (on the followers they arrive).
  std::filesystem::path write_own_levels(std::string dir, std::string fingerprint, int keep, bool from_leader) const;
  io::CheckpointRead restore_own_levels(std::string run_dir, bool from_leader);
  io::FieldSnapshot write_field_levels(std::string dir, bool from_leader) const;
  void restore_state_impl(const io::Checkpoint& c);
  std::unique_ptr<fluid::NavierStokes> ns_;
  fluid::StaggeredVector f_;
  ib::SpreadRecord spread_record_;  // what f_ holds since the last spread (nothing else writes f_)
  fluid::FlowField stokes_flow_;
  std::unique_ptr<fluid::VariableViscositySolver> variable_stokes_;  // Re = 0 and lambda != 1
  std::unique_ptr<IndicatorBuilder> indicator_;                       // only when lambda != 1
  fluid::RealArray indicator_field_, viscosity_excess_;               // I_c; sum_c (lambda_c - 1) I_c
  fluid::ViscosityField mu_;
  // On slabs, the sampler of the fluid snapshots (made at the first one).
  mutable std::optional<FieldSampler> field_sampler_;
  int krylov_last_ = 0, krylov_max_ = 0;
  long krylov_total_ = 0;
  ib::Lattice lattice_[3];
  std::vector<Capsule> capsules_;
  Repulsion repulsion_;
  VolumeCorrection volume_correction_;
  Separation separation_;
  std::vector<double> volume_;  // of each capsule's force surface at X^n [a^3]
  std::vector<double> energy_;  // each capsule's membrane energy there, in-plane + bending [mu shear rate a^3]
  CapsuleOwners owners_;        // which rank computes which capsule (every capsule this process's without MPI)
  std::optional<ib::MarkerTransfer> transfer_;  // the weights of every marker at X^n, for spreading and interpolation
  std::vector<const std::vector<Vec3>*> marker_sets_, force_sets_;  // per capsule: x and F (sized once)
  std::vector<std::vector<Vec3>*> velocity_sets_;                    // per capsule: U
  // U_I with the velocity correction of cfg.ib.velocity_correction (sim/marker_velocity.hpp); per
  // capsule the control-mesh normals at the markers (full only) and the kink term's viscosity.
  std::optional<MarkerVelocity> marker_velocity_;
  std::vector<std::vector<Vec3>> marker_normals_;
  std::vector<double> kink_viscosity_;
  std::vector<std::exception_ptr> force_errors_;                     // per capsule: of the last compute_forces()
  std::vector<std::string> marker_names_;   // "capsule c control point", for error messages
  std::vector<std::string> quadrature_names_;  // "capsule c quadrature point" (indicator)
  std::vector<double> initial_volume_;
  // Tank-treading phase: one control point per capsule (near the shear plane
  // through the centroid, far from the axis) and its unwrapped angle, updated
  // every step so that no turn is missed between output rows.
  std::vector<int> marker_;
  std::vector<double> phase_;
  std::vector<std::vector<subdivision::SurfaceJet>> reference_jets_;  // per capsule, for strains and tensions
  StepEstimate estimate_{};
  double t_ = 0, dt_ = 0;
  long steps_ = 0, total_steps_ = 0;
  int substeps_ = 1;               // sub-steps per step (retry_finer)
  long substep_window_left_ = 0;   // steps still to take at substeps_ before halving them
  long substep_window_ = 0;        // time.substep_window in steps
  long retries_ = 0;               // retry_finer calls that went on (this run, resumes included)
  long retried_from_step_ = -1;    // the state the last retry went back to, and its sub-steps
  int retried_substeps_ = 1;
};

}  // namespace capsflow::sim
