#include "capsflow/packing/bodies.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "capsflow/mesh/shapes.hpp"

namespace capsflow::packing {

namespace {

constexpr double pi = std::numbers::pi;

// Support of the revolution body in a direction at angle theta from the
// axis: max over the meridian of r sin(theta) + z |cos(theta)| (the mirror
// half and the other azimuths give no more).
double revolution_support(const std::vector<std::array<double, 2>>& profile, double sin_t, double cos_t) {
  double h = -1e300;
  for (const auto& [r, z] : profile) h = std::max(h, r * sin_t + z * cos_t);
  return h;
}

// The meridian points that can give the maximum above: those no other point dominates (r' >= r
// and z' >= z). Since sin, cos >= 0 and rounding is monotone, a dominated point's rounded
// r sin + z cos never exceeds its dominator's, so the maximum over these is bitwise the maximum
// over all. For the biconcave cell this drops the dimple (z grows with r there): about half the
// points, and the packing calls the support function for every trial placement (a third of the
// 74-cell set-up before).
std::vector<std::array<double, 2>> undominated(std::vector<std::array<double, 2>> points) {
  // By r descending (z descending among equal r): a point survives if its z beats every z so far.
  std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) { return a[0] != b[0] ? a[0] > b[0] : a[1] > b[1]; });
  std::vector<std::array<double, 2>> kept;
  double best_z = -1e300;
  for (const auto& p : points)
    if (p[1] > best_z) {
      kept.push_back(p);
      best_z = p[1];
    }
  return kept;
}

// Least-volume spheroid (A, A, C) with sqrt(A^2 sin^2 + C^2 cos^2) >= h(theta) + m
// for every theta. For each A >= h(pi/2) + m the least C follows from the
// constraint; A is scanned and the best A^2 C kept. The constraint is met
// on a 4000-angle grid. Between grid points (spacing d = pi/8000) both
// support functions change by at most their Lipschitz constant (the radius,
// < 1.5 a for our shapes) times d/2, so the shortfall is below 3 d/2 * 1.5 a
// = 6e-4 a; growing both axes by 0.2 % adds at least 0.002 C >= 1.5e-3 a.
Vec3 bounding_spheroid(const Shape& s, double margin) {
  constexpr int n_theta = 4000, n_a = 200;
  std::vector<double> sin_t(n_theta + 1), cos_t(n_theta + 1), h(n_theta + 1);
  for (int k = 0; k <= n_theta; ++k) {
    const double t = 0.5 * pi * k / n_theta;
    sin_t[k] = std::sin(t);
    cos_t[k] = std::cos(t);
    h[k] = s.support({sin_t[k], 0.0, cos_t[k]}) + margin;
  }
  const double a_min = h[n_theta];
  double best_a = 0, best_c = 0, best_v = 1e300;
  for (int j = 0; j <= n_a; ++j) {
    const double A = a_min * (1.0 + 1.0 * j / n_a);  // up to twice the rim radius
    double C = h[0];
    for (int k = 0; k < n_theta; ++k) {
      const double need = h[k] * h[k] - A * A * sin_t[k] * sin_t[k];
      if (need > 0) C = std::max(C, std::sqrt(need) / cos_t[k]);
    }
    if (A * A * C < best_v) {
      best_v = A * A * C;
      best_a = A;
      best_c = C;
    }
  }
  constexpr double safety = 1.002;
  return {safety * best_a, safety * best_a, safety * best_c};
}

}  // namespace

double Shape::support(const Vec3& n) const {
  if (kind == Kind::ellipsoid)
    return std::sqrt(axes.x * axes.x * n.x * n.x + axes.y * axes.y * n.y * n.y + axes.z * axes.z * n.z * n.z);
  const double sin_t = std::sqrt(n.x * n.x + n.y * n.y), cos_t = std::abs(n.z);
  return revolution_support(front, sin_t, cos_t) + chord_margin;
}

double Shape::radius() const {
  if (kind == Kind::ellipsoid) return std::max({axes.x, axes.y, axes.z});
  double r2 = 0;
  for (const auto& [r, z] : profile) r2 = std::max(r2, r * r + z * z);
  return std::sqrt(r2);
}

Vec3 Shape::bounding_ellipsoid(double margin) const {
  if (kind == Kind::revolution) return bounding_spheroid(*this, margin);
  // h_E(n) = |diag(a) n|; scaling by (1 + m / a_min) adds (m / a_min) |diag(a) n| >= m.
  const double grow = 1.0 + margin / std::min({axes.x, axes.y, axes.z});
  return axes * grow;
}

Shape sphere_shape() { return ellipsoid_shape({1, 1, 1}); }

Shape ellipsoid_shape(const Vec3& axes) {
  Shape s;
  s.kind = Shape::Kind::ellipsoid;
  s.axes = axes;
  s.volume = 4.0 / 3.0 * pi * axes.x * axes.y * axes.z;
  return s;
}

Shape revolution_shape(std::vector<std::array<double, 2>> profile, double chord_margin, double volume) {
  Shape s;
  s.kind = Shape::Kind::revolution;
  s.front = undominated(profile);
  s.profile = std::move(profile);
  s.chord_margin = chord_margin;
  s.volume = volume;
  return s;
}

Shape evans_fung_shape(double R0) {
  using EF = mesh::EvansFung;
  // Meridian points evenly spaced in the sphere angle phi (r = R0 sin phi),
  // which crowds them at the rim where the profile turns fastest.
  constexpr int n = 2000;
  std::vector<std::array<double, 2>> profile;
  for (int k = 0; k <= n; ++k) {
    const double r = R0 * std::sin(0.5 * pi * k / n);
    profile.push_back({r, EF::half_thickness(r, R0)});
  }
  // V = 2 pi int_0^R0 2 z(r) r dr = pi R0^3 int_0^1 sqrt(1-u) (C0 + C2 u + C4 u^2) du
  //   = pi R0^3 (2/3 C0 + 4/15 C2 + 16/105 C4)   (u = (r/R0)^2).
  // Chords 2000 points apart (at most pi R0 / 4000) sag by (pi R0 / 4000)^2 / (8 r_c)
  // < 3e-7 R0 for the smallest radius of curvature r_c ~ 0.3 R0 (at the rim).
  return revolution_shape(std::move(profile), 1e-6 * R0,
                          pi * R0 * R0 * R0 * (2.0 / 3.0 * EF::C0 + 4.0 / 15.0 * EF::C2 + 16.0 / 105.0 * EF::C4));
}

}  // namespace capsflow::packing
