#pragma once
// U_I, the velocity at the markers, as [ib] velocity_correction asks for it
// (ib/velocity_correction.hpp, V1): the plain interpolation J u (none); J of the sharpened field
// u − beta sum_k δ_k² u (smoothing); and, for full, the kink term from g_I = J S (P_t F)(X_I), each
// marker's force projected on its own tangent plane, spread and interpolated back with the step's
// weights. Projecting before the spread keeps the normal forces of nearby, differently oriented
// parts of a membrane (a red cell's rim, curved below the kernel's width) out of the tangential
// force a marker sees; reading it from the grid filters it as the fluid sees it.
//
// One object serves the time step (sim::Simulation), the sphere study (sim/sphere_mobility) and
// the tests, so the three cannot drift apart. Buffers: the grids at construction, the per-marker
// ones on the first call with given sizes; later calls do not allocate.
#include <vector>

#include "capsflow/config/config.hpp"
#include "capsflow/core/vec3.hpp"
#include "capsflow/fluid/grid.hpp"
#include "capsflow/ib/kernels.hpp"
#include "capsflow/ib/marker_transfer.hpp"

namespace capsflow::sim {

// The markers' tangential forces P_t F = F - (F.n) n and their g_I, per set, with the views the
// transfer takes: shared by MarkerVelocity and the MPI slabs' version (sim/slab_coupling.hpp).
struct TangentialForces {
  std::vector<std::vector<Vec3>> tangential, g;
  std::vector<const std::vector<Vec3>*> tangential_sets;
  std::vector<std::vector<Vec3>*> g_sets;
  // Sized as `forces` (allocates on the first call only), tangential = P_t F with `normals`.
  void project(const std::vector<const std::vector<Vec3>*>& forces, const std::vector<std::vector<Vec3>>& normals);
};

class MarkerVelocity {
 public:
  MarkerVelocity(const fluid::Grid& grid, ib::Kernel kernel, config::VelocityCorrectionChoice choice);

  // Whether the calls below read the markers' normals (full only).
  bool needs_normals() const { return choice_ == config::VelocityCorrectionChoice::full; }

  // After the step's spread, at the markers `transfer` located: g_I for every set (full only; a
  // no-op otherwise). `normals[c]` unit outward normals at set c's markers, `forces[c]` their F_I
  // [mu shear rate a^2].
  void spread_tangential(const ib::MarkerTransfer& transfer, const std::vector<std::vector<Vec3>>& normals,
                         const std::vector<const std::vector<Vec3>*>& forces);

  // U_I into out[c] [shear rate a] from the velocity u (its x-component meets the walls at
  // u_bottom, u_top), by (V1); `kink_viscosity[c]` μ̄ of set c (ib::kink_viscosity) and `normals`
  // are read for full only.
  void interpolate(const ib::MarkerTransfer& transfer, const fluid::StaggeredVector& u, double u_bottom, double u_top,
                   const std::vector<std::vector<Vec3>>& normals, const std::vector<double>& kink_viscosity,
                   const std::vector<std::vector<Vec3>*>& out);

  // g_I of the last spread_tangential() [mu shear rate / a], per set.
  const std::vector<std::vector<Vec3>>& tangential_density() const { return t_.g; }

 private:
  fluid::Grid grid_;
  ib::KernelSpec spec_;
  config::VelocityCorrectionChoice choice_;
  fluid::StaggeredVector sharpened_;  // smoothing and full
  fluid::StaggeredVector tangential_field_;  // full: S (P_t F)
  TangentialForces t_;
};

}  // namespace capsflow::sim
