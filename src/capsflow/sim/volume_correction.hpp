#pragma once
// Per-capsule volume conservation (docs/suspension.md, "Corrections").
//
// Why: the velocity the immersed boundary interpolates at the markers is not exactly
// divergence-free on the membrane, so a capsule's volume drifts. The 6-cell suspension at
// h = a/4 lost 1-5 % of its cells' volumes by shear-rate time 20 and stopped at 34 on the volume
// guard; over 1000 shear times any drift of this size is fatal.
//
// The correction: the smallest control-point displacement (in the norm sum_I |dx_I|^2) that
// restores the initial volume V_0 to first order,
//     dx_I = delta g_I,   g_I = dV/dx_I,   delta = (V_0 - V) / sum_I |g_I|^2,
// the discrete form of the optimal volume correction of Siguenza et al. (a displacement along
// the normals, weighted by area: g_I ~ A_I n_I on a smooth mesh). V and g are those of the
// limit surface at the control points just advanced (and moved by the separation,
// sim/separation.hpp): project() is the last stage of every step, so every state the run writes
// or computes forces on has |V - V_0| = O(delta^2), a few 1e-7 of V_0, whatever one step leaked.
// (Until 2026-12-18 the correction was computed at X^n and added to the advance X^n -> X^{n+1}:
// then each step's own leak stayed in X^{n+1}, up to 0.12 % in the 74-cell run where cells press
// on each other, and a cell the separation moved needed a second correction; docs/suspension.md.)
// The cost: one limit evaluation per capsule and step beside the forces' one.
// The displacement is the same for any thread count (each capsule by one thread, a single one
// by all of them with every sum in a fixed order).
#include <vector>

#include "capsflow/core/vec3.hpp"
#include "capsflow/sim/capsule.hpp"
#include "capsflow/sim/capsule_owners.hpp"

namespace capsflow::sim {

class VolumeCorrection {
 public:
  explicit VolumeCorrection(bool enabled) : enabled_(enabled) {}
  bool enabled() const { return enabled_; }

  // Sizes the scratch for these capsules (once, before the time loop: no allocation in it).
  void reserve(const std::vector<Capsule>& capsules);

  // Moves every capsule's control points by delta g so that its limit surface has the volume
  // `initial[c]` [a^3] again (to second order). Nothing when the correction is off.
  // On MPI slabs (sim/capsule_owners.hpp) each rank corrects the capsules it owns, then every rank
  // gets their control points and records from the owners. Collective when `owners` is distributed.
  void project(std::vector<Capsule>& capsules, const std::vector<double>& initial,
               const CapsuleOwners& owners = CapsuleOwners());
  // The same for capsule c alone.
  void project_one(std::size_t c, Capsule& cap, double initial);

  // Sum over the steps so far of the root-mean-square control-point displacement [a], per capsule.
  const std::vector<double>& cumulative_shift() const { return shift_; }
  void set_cumulative_shift(std::vector<double> s) { shift_ = std::move(s); }

 private:
  bool enabled_;
  std::vector<std::vector<subdivision::SurfaceJet>> jets_;  // per capsule: the surface to correct
  std::vector<std::vector<Vec3>> g_;                        // per capsule: dV/dx_I, then delta g_I
  std::vector<std::vector<Vec3>> entries_;                  // per capsule: the gradient's stencil-entry terms
  std::vector<double> shift_;
};

}  // namespace capsflow::sim
