#include "capsflow/mesh/shapes.hpp"

#include <algorithm>
#include <cmath>

namespace capsflow::mesh {

TriMesh ellipsoid(const TriMesh& unit_sphere, const Vec3& semi_axes) {
  TriMesh m = unit_sphere;
  for (auto& p : m.vertices) p = {semi_axes.x * p.x, semi_axes.y * p.y, semi_axes.z * p.z};
  return m;
}

double EvansFung::half_thickness(double r, double R0) {
  const double rho2 = std::min(1.0, (r / R0) * (r / R0));
  return 0.5 * R0 * std::sqrt(1.0 - rho2) * (C0 + C2 * rho2 + C4 * rho2 * rho2);
}

TriMesh evans_fung(const TriMesh& unit_sphere, double R0) {
  TriMesh m = unit_sphere;
  for (auto& p : m.vertices) {
    const double rho2 = p.x * p.x + p.y * p.y;
    p = {R0 * p.x, R0 * p.y, 0.5 * R0 * p.z * (EvansFung::C0 + EvansFung::C2 * rho2 + EvansFung::C4 * rho2 * rho2)};
  }
  return m;
}

}  // namespace capsflow::mesh
