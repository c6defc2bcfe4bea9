#pragma once
// Shape of a capsule from its limit surface: centroid, volume, area, the
// second moments of the enclosed volume and the Taylor deformation parameter
// D = (L - B)/(L + B) and inclination theta in the shear plane (x, y), as in
// Ramanujan & Pozrikidis (1998).
//
// The second moments M_ij = int_V (x - c)_i (x - c)_j dV come from the
// divergence theorem, div(x_i x_j x) = 5 x_i x_j, so M_ij = (1/5) int x_i x_j
// (x . n) dA (coordinates relative to the centroid). An ellipsoid with
// semi-axes s_k has M = (V/5) diag(s_k^2): the semi-axes of the equivalent
// ellipsoid are sqrt(5 mu_k / V) for the eigenvalues mu_k, and L, B are those of
// the (x, y) block; theta is the angle of L's axis to the x axis, in
// (-pi/2, pi/2] [rad].
#include <array>
#include <vector>

#include "capsflow/core/vec3.hpp"
#include "capsflow/subdivision/stencils.hpp"

namespace capsflow::analysis {

struct CapsuleShape {
  Vec3 centroid;                  // [a]
  double volume = 0, area = 0;    // [a^3], [a^2]
  std::array<double, 6> moments{};  // M_xx, M_xy, M_xz, M_yy, M_yz, M_zz [a^5]
  double L = 0, B = 0;            // equivalent-ellipsoid semi-axes in the shear plane [a]
  double D = 0;                   // (L - B) / (L + B)
  double theta = 0;               // inclination of L to the flow direction [rad]
};

CapsuleShape capsule_shape(const subdivision::SurfaceStencils& stencils, const std::vector<subdivision::SurfaceJet>& jets);

}  // namespace capsflow::analysis
