#pragma once
// g_I = J S (P_t F)(X_I), the tangential force density a marker sees, for the kink term of the
// velocity correction (ib/velocity_correction.hpp, V1): each marker's force projected on its own
// tangent plane, spread onto the face grids and interpolated back at the markers with the weights
// of this step. Projecting before the spread keeps the normal forces of nearby, differently
// oriented parts of a membrane (a red cell's rim, curved on a scale below the kernel's width) out
// of the tangential force a marker sees; reading it from the grid filters it as the fluid sees it.
// Every buffer is sized on the first call with given sizes; later calls do not allocate.
#include <vector>

#include "capsflow/core/vec3.hpp"
#include "capsflow/fluid/grid.hpp"
#include "capsflow/ib/marker_transfer.hpp"

namespace capsflow::sim {

class TangentialForceDensity {
 public:
  explicit TangentialForceDensity(const fluid::Grid& grid) : grid_(grid), field_(grid) {}

  // Per capsule: `normals` (unit, at the markers located last in `transfer`), `forces` F_I
  // [mu shear rate a^2]; `out` g_I [mu shear rate / a].
  void compute(const ib::MarkerTransfer& transfer, const std::vector<std::vector<Vec3>>& normals,
               const std::vector<const std::vector<Vec3>*>& forces, const std::vector<std::vector<Vec3>*>& out);

 private:
  fluid::Grid grid_;
  fluid::StaggeredVector field_;
  std::vector<std::vector<Vec3>> tangential_;
  std::vector<const std::vector<Vec3>*> sets_;
};

}  // namespace capsflow::sim
