#include "capsflow/analysis/taylor_deformation.hpp"

#include <cmath>

#include "capsflow/subdivision/surface_geometry.hpp"

namespace capsflow::analysis {

CapsuleShape capsule_shape(const subdivision::SurfaceStencils& s, const std::vector<subdivision::SurfaceJet>& jets) {
  CapsuleShape out;
  const auto I = subdivision::integrate(s, jets);
  out.centroid = I.centroid;
  out.volume = I.volume;
  out.area = I.area;
  for (int p = 0; p < s.point_count(); ++p) {
    const Vec3 m = cross(jets[p].a1, jets[p].a2);  // n dA per unit parametric area
    const Vec3 r = jets[p].x - out.centroid;
    const double w = s.weight(p) * dot(r, m) / 5.0;
    out.moments[0] += w * r.x * r.x;
    out.moments[1] += w * r.x * r.y;
    out.moments[2] += w * r.x * r.z;
    out.moments[3] += w * r.y * r.y;
    out.moments[4] += w * r.y * r.z;
    out.moments[5] += w * r.z * r.z;
  }
  // Eigen-decomposition of the (x, y) block [[Mxx, Mxy], [Mxy, Myy]].
  const double a = out.moments[0], b = out.moments[1], d = out.moments[3];
  const double mean = 0.5 * (a + d), half = std::sqrt(0.25 * (a - d) * (a - d) + b * b);
  const double big = mean + half, small = mean - half;
  out.L = std::sqrt(5.0 * big / out.volume);
  out.B = std::sqrt(5.0 * std::max(small, 0.0) / out.volume);
  out.D = (out.L - out.B) / (out.L + out.B);
  out.theta = 0.5 * std::atan2(2.0 * b, a - d);  // direction of the larger eigenvalue
  return out;
}

}  // namespace capsflow::analysis
