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

EvansFung::Curvatures EvansFung::curvatures(double r, double R0) {
  // z = (R0/2) g(s) with s = (r/R0)^2, g(s) = sqrt(1 - s) P(s).
  const double s = (r / R0) * (r / R0), q = std::sqrt(1.0 - s);
  const double P = C0 + C2 * s + C4 * s * s, dP = C2 + 2 * C4 * s, ddP = 2 * C4;
  const double dg = -P / (2 * q) + q * dP;
  const double ddg = -dP / q - P / (4 * q * q * q) + q * ddP;
  const double dz = (r / R0) * dg;
  const double ddz = dg / R0 + 2 * r * r * ddg / (R0 * R0 * R0);
  const double w = 1 + dz * dz;
  const double k1 = ddz / std::pow(w, 1.5), k2 = dz / (r * std::sqrt(w));
  return {-0.5 * (k1 + k2), k1 * k2};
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
