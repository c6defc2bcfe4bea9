#include "capsflow/mesh/quality.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace capsflow::mesh {

double aspect_ratio(const Vec3& p, const Vec3& q, const Vec3& s) {
  // R = abc / (4A), r = A / (semi-perimeter): R / (2r) = abc (a + b + c) / (16 A^2).
  const double a = norm(q - s), b = norm(s - p), c = norm(p - q);
  const double twice_area = norm(cross(q - p, s - p));
  if (!(twice_area > 0)) return std::numeric_limits<double>::infinity();
  return a * b * c * (a + b + c) / (4.0 * twice_area * twice_area);
}

MeshQuality mesh_quality(const std::vector<Face>& faces, const std::vector<Vec3>& x) {
  MeshQuality q;
  q.min_angle = std::numbers::pi;
  double sum = 0;
  for (const auto& f : faces) {
    for (int k = 0; k < 3; ++k) {
      const Vec3 u = x[f[(k + 1) % 3]] - x[f[k]], v = x[f[(k + 2) % 3]] - x[f[k]];
      const double angle = std::atan2(norm(cross(u, v)), dot(u, v));  // accurate also near 0 and pi
      q.min_angle = std::min(q.min_angle, angle);
      q.max_angle = std::max(q.max_angle, angle);
    }
    const double r = aspect_ratio(x[f[0]], x[f[1]], x[f[2]]);
    q.max_aspect_ratio = std::max(q.max_aspect_ratio, r);
    sum += r;
  }
  if (!faces.empty()) q.mean_aspect_ratio = sum / static_cast<double>(faces.size());
  return q;
}

}  // namespace capsflow::mesh
