#pragma once
// Variable viscosity mu(x) = 1 + (lambda - 1) I(x): the stress divergence Div[mu (Grad u + Grad u^T)]
// on the MAC grid, and the (generalised) Stokes solve with it by preconditioned GMRES.
//
// Where mu is needed (units: outer viscosity):
//   centre  (cell centres)                          normal stresses tau_xx, tau_yy, tau_zz
//   xy      (x-face i, y-face j, z-centre k), j in [0,Ny]   tau_xy  (layout of a y-face field)
//   xz      (x-face i, y-centre j, z-face k)                tau_xz  (layout of a centre field)
//   yz      (x-centre i, y-face j, z-face k), j in [0,Ny]   tau_yz  (layout of a y-face field)
// from_indicator() takes I at the cell centres and averages mu to the edges (arithmetic mean of the
// 4 centres around an edge, 2 on a wall edge); from_function() samples a given mu(x, y, z) at each.
//
// Solve: alpha u' - beta Div[mu (Grad u + Grad u^T)] + Grad p = f, Div u = 0, u = u' + U with
// U = (c + s y, 0, 0) the walls' part of the base flow (base_flow.hpp). With the constant-viscosity solver S0 (alpha, beta mu0) this is the fixed point
//   u' = S0(f + beta V_mu(U) + K u'),   K u' = beta [V_mu(u') - mu0 Lap_h u'] = beta V_{mu-mu0}(u')
// (for discretely divergence-free u', Div[mu0 (Grad u' + Grad u'^T)] = mu0 Lap_h u' exactly), solved as
// (I - S0 K) u' = S0(f + beta V_mu(U)) by restarted GMRES. Every Krylov vector is an S0 output, so
// the iterate is divergence-free to round-off; the final u', p come from one more S0 solve.
// All storage (restart + 4 vector fields, 4 arrays of mu - mu0) is allocated in the constructor.
//
// On MPI slabs (slab.hpp; issue #16) the same solver runs on each rank's levels: S0 is the slab
// Stokes solver, the stress divergence reads one halo level of the velocity and of mu on each side
// (slab_halo.hpp), and every dot product is the whole grid's: per-level partial sums gathered from
// the ranks and added in level order. So the iterates, the iteration count and the solution are the
// whole grid's bit for bit under the conditions of slab_stokes.hpp, for any number of ranks.
#include <mpi.h>

#include <array>
#include <functional>
#include <optional>
#include <vector>

#include "capsflow/core/thread_share.hpp"
#include "capsflow/fluid/base_flow.hpp"
#include "capsflow/fluid/grid.hpp"
#include "capsflow/fluid/slab.hpp"
#include "capsflow/fluid/slab_halo.hpp"
#include "capsflow/fluid/slab_stokes.hpp"
#include "capsflow/fluid/stokes.hpp"

namespace capsflow::fluid {

// The y-levels a call reads and writes when its fields hold only some levels (MPI slabs): row 0 of
// the inputs (velocity, indicator, viscosity) is the whole grid's level `first`, row 0 of the
// outputs is level `out_first`; the cell levels `cells` and the y-faces `faces` are computed. The
// arithmetic at a level is the whole grid's there, so the results are the same bits.
struct LevelSpan {
  int first = 0, out_first = 0;
  ItemRange cells{0, 0}, faces{0, 0};
  static LevelSpan whole(const Grid& g) { return {0, 0, {0, g.ny}, {0, g.ny + 1}}; }
  // A slab's own levels (its cells, the faces below them and, at the top, the top wall's) with
  // inputs from the level below its first (slab_halo.hpp with one level below: `first`).
  static LevelSpan slab(const Grid& g, const Slab& s, int first);
  // What a slab's mu must hold for that: its cells and the nj + 1 y-faces around them (with
  // `first` from slab_halo.hpp with one level on each side; ViscosityField::assign_indicator).
  static LevelSpan slab_viscosity(const Slab& s, int first);
};

struct ViscosityField {
  RealArray centre, xy, xz, yz;
  ViscosityField() = default;
  explicit ViscosityField(const Grid& g);  // mu = 1 everywhere
  static ViscosityField from_indicator(const Grid& g, const RealArray& indicator_centres, double lambda);
  // The same in place, into a field already sized for g (no allocation: for the time loop).
  void assign_indicator(const Grid& g, const RealArray& indicator_centres, double lambda);
  // On some levels: indicator_centres holds the centre levels [span.first, span.first + rows); mu's
  // four arrays hold rows from the same level span.first (centre, xz: as many rows as the indicator;
  // xy, yz: one more). Sets mu at every centre row, xz on span.cells, xy and yz on span.faces (an
  // edge averages the centres on both sides of its face, which the rows must hold).
  void assign_indicator(const Grid& g, const RealArray& indicator_centres, double lambda, const LevelSpan& span);
  // mu = 1 on rows of the centre levels [first, first + centre_levels) and one y-face more.
  ViscosityField(const Grid& g, int centre_levels);
  static ViscosityField from_function(const Grid& g, const std::function<double(double, double, double)>& mu);
  double min() const;
  double max() const;
};

// Div[mu (Grad u + Grad u^T)] on the faces (y-component on interior faces, wall levels 0); u and w
// reach the walls through the ghost values of operators.hpp with wall x-velocities ub, ut.
void viscous_stress_divergence(const Grid& g, const ViscosityField& mu, const StaggeredVector& u, double ub,
                               double ut, StaggeredVector& out);
// The same on some levels: velocity (u, v, w) and mu with rows from span.first, out from
// span.out_first; x and z on span.cells, y on span.faces (0 on a wall face). Level j reads the
// velocity at j - 1 .. j + 1 and mu at j - 1 .. j + 1.
void viscous_stress_divergence(const Grid& g, const ViscosityField& mu, const std::array<const double*, 3>& velocity,
                               double ub, double ut, const std::array<double*, 3>& out, const LevelSpan& span);

struct KrylovOptions {
  double tolerance = 1e-10;   // on the preconditioned residual, relative to |S0 (f + beta V_mu(U))|
  int max_iterations = 200;   // total GMRES iterations (each one constant-viscosity solve)
  int restart = 30;           // Krylov vectors kept (memory: restart + 4 vector fields)
  // Start from the perturbation u - U of the flow that solve()'s `out` holds on entry (in a time
  // loop the last step's solution, a close guess: 2.4-3x fewer iterations, docs/performance.md)
  // instead of 0. The tolerance stays relative to |S0 b0|.
  bool guess_from_flow = false;
};

// A good preconditioner viscosity for mu in [mu_min, mu_max]: their geometric mean (docs/fluid.md).
double preconditioner_viscosity(double mu_min, double mu_max);

struct KrylovReport {
  int iterations = 0;
  double residual = 0;  // final relative preconditioned residual
};

class VariableViscositySolver {
 public:
  // alpha >= 0 (rho/dt), beta > 0 (1 for Stokes, 1/2 for Crank-Nicolson); mu0 fixed here.
  VariableViscositySolver(const Grid& grid, double alpha, double beta, double mu0, KrylovOptions options,
                          int threads = 1, Planning planning = Planning::measure, BaseFlow base = BaseFlow::shear());
  // The same on the MPI slabs of `comm` (slab.hpp): fields in slab_vector / slab_flow layout, mu in
  // the layout of span() and centre_levels(). Collective, as is every solve.
  VariableViscositySolver(const Grid& grid, double alpha, double beta, double mu0, KrylovOptions options, MPI_Comm comm,
                          int threads, Planning planning, BaseFlow base);

  // Total velocity (walls moving) and pressure into out (whose flow on entry is the first iterate
  // with options.guess_from_flow). Throws NumericalError if GMRES does not reach the tolerance
  // within max_iterations (on every rank alike: the residuals are global).
  KrylovReport solve(const ViscosityField& mu, const StaggeredVector& f, FlowField& out);

  double mu0() const { return mu0_; }
  StokesSolver& preconditioner() { return *s0_; }  // the whole grid's S0 (not on slabs)
  // The levels mu must hold: the whole grid, or on slabs this rank's levels with one halo level on
  // each side (from first: rows of the centre levels [first, first + centre_levels)).
  const LevelSpan& span() const { return span_; }
  int centre_levels() const { return centre_levels_; }
  // The slab (the whole grid's single slab without MPI).
  const Slab& slab() const { return slab_; }
  // Seconds in the preconditioner's all-to-alls, the halos and the dot products' gathers (slabs).
  double communication_seconds() const;

 private:
  // What both constructors share: the coefficients and their checks.
  VariableViscositySolver(const Grid& grid, double alpha, double beta, double mu0, KrylovOptions options, int threads,
                          BaseFlow base, MPI_Comm comm);
  void allocate(const Grid& g, const Slab& s);
  void precondition(const StaggeredVector& f, StaggeredVector& u, RealArray& p);  // S0
  void stress(const ViscosityField& mu, const StaggeredVector& x, double ub, double ut, StaggeredVector& out);
  void coupling(const StaggeredVector& x);                    // k_ = K x
  void apply(const StaggeredVector& x, StaggeredVector& y);  // y = (I - S0 K) x
  double dot(const StaggeredVector& a, const StaggeredVector& b) const;
  double axpy_dot(double alpha, const StaggeredVector& x, StaggeredVector& w, const StaggeredVector& b) const;
  template <class Vector, class Level>  // Vector: StaggeredVector, const or not
  double level_sums(Vector& a, const StaggeredVector& b, Level&& level) const;
  void axpy(double a, const StaggeredVector& x, StaggeredVector& y) const;  // y += a x
  void scale(double a, StaggeredVector& x) const;
  void take_guess(const FlowField& out);  // x_ = out.u - U on this rank's levels
  [[noreturn]] void throw_not_converged(const ViscosityField& mu, const KrylovReport& rep) const;

  Grid grid_;
  double alpha_, beta_, mu0_;
  BaseFlow base_;
  KrylovOptions opt_;
  int threads_;
  MPI_Comm comm_ = MPI_COMM_NULL;  // slabs; MPI_COMM_NULL for the whole grid
  Slab slab_;
  LevelSpan span_;
  int centre_levels_ = 0;
  std::optional<StokesSolver> s0_;          // whole grid
  std::optional<SlabStokesSolver> slab_s0_;  // or slabs
  std::array<std::optional<SlabHalo>, 3> halo_;  // slabs: u, v, w one level each side
  std::array<RealArray, 3> ghosted_;
  std::vector<StaggeredVector> v_;  // Krylov basis, restart + 1
  StaggeredVector x_, k_, b0_;
  ViscosityField dmu_;  // mu - mu0
  RealArray p_;
  mutable std::vector<double> partials_;  // per-level dot-product sums, whole grid's order
  mutable std::vector<double> own_partials_;  // slabs: this rank's, x then y then z
  mutable std::vector<double> gathered_;      // slabs: every rank's, in rank order
  std::vector<int> gather_counts_, gather_offsets_;
  mutable double gather_seconds_ = 0;
  double halo_seconds_ = 0;
  std::vector<double> h_, cs_, sn_, g_, y_;  // Hessenberg (column-major, restart+1 rows), rotations
};

}  // namespace capsflow::fluid
