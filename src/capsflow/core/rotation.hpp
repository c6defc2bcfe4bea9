#pragma once
// Rotations of 3-D space: a 3x3 matrix type, the axis-angle form the
// configuration uses ([[capsule]] orientation = [axis_x, axis_y, axis_z,
// angle]) and unit quaternions, which the random packing samples and moves.
// One implementation of axis-angle -> matrix (Rodrigues' formula) is shared
// by the packer and the capsule set-up so that both place the same body.
#include <array>
#include <cmath>

#include "capsflow/core/vec3.hpp"

namespace capsflow {

// Row-major 3x3 matrix; m[i][j] is row i, column j.
struct Mat3 {
  std::array<std::array<double, 3>, 3> m{};

  static constexpr Mat3 identity() { return Mat3{{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}}; }
  constexpr Vec3 operator*(const Vec3& v) const {
    return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z, m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
  }
  constexpr Mat3 operator*(const Mat3& b) const {
    Mat3 c;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) c.m[i][j] = m[i][0] * b.m[0][j] + m[i][1] * b.m[1][j] + m[i][2] * b.m[2][j];
    return c;
  }
  constexpr Mat3 transposed() const {
    Mat3 t;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) t.m[i][j] = m[j][i];
    return t;
  }
};

// Rotation by `angle` [rad] about `axis` (any non-zero length; normalised
// here), counter-clockwise looking down the axis (Rodrigues' formula
// R = cos a I + sin a [k]x + (1 - cos a) k k^T).
inline Mat3 rotation_from_axis_angle(const Vec3& axis, double angle) {
  const Vec3 k = normalized(axis);
  const double c = std::cos(angle), s = std::sin(angle), C = 1 - c;
  return Mat3{{{{c + k.x * k.x * C, k.x * k.y * C - k.z * s, k.x * k.z * C + k.y * s},
                {k.y * k.x * C + k.z * s, c + k.y * k.y * C, k.y * k.z * C - k.x * s},
                {k.z * k.x * C - k.y * s, k.z * k.y * C + k.x * s, c + k.z * k.z * C}}}};
}

// Unit quaternion w + x i + y j + z k (the rotation by 2 acos(w) about (x, y, z)).
struct Quaternion {
  double w = 1, x = 0, y = 0, z = 0;
};

inline Quaternion operator*(const Quaternion& a, const Quaternion& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

inline Quaternion normalized(const Quaternion& q) {
  const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  return {q.w / n, q.x / n, q.y / n, q.z / n};
}

inline Quaternion quaternion_from_axis_angle(const Vec3& axis, double angle) {
  const Vec3 k = normalized(axis);
  const double s = std::sin(0.5 * angle);
  return {std::cos(0.5 * angle), s * k.x, s * k.y, s * k.z};
}

// Axis and angle in [0, pi] of a unit quaternion; the identity gives the
// axis (0, 0, 1) and angle 0.
struct AxisAngle {
  Vec3 axis{0, 0, 1};
  double angle = 0;  // [rad]
};
inline AxisAngle axis_angle(const Quaternion& q_in) {
  const Quaternion q = q_in.w < 0 ? Quaternion{-q_in.w, -q_in.x, -q_in.y, -q_in.z} : q_in;  // same rotation
  const double s = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
  if (s < 1e-300) return {};
  return {{q.x / s, q.y / s, q.z / s}, 2.0 * std::atan2(s, q.w)};
}

}  // namespace capsflow
