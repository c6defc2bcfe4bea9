#pragma once
// The capsule shapes as the random packing sees them: the exact initial
// shape in its body frame (centroid at the origin) through its support
// function, and an ellipsoid that bounds the shape grown by a margin.
//
// Pairs are tested on the bounding ellipsoids (exactly, by the
// Perram-Wertheim function, contact.hpp); walls on the exact shape. For the
// sphere the bounding ellipsoid is the shape itself; for an ellipsoid it is
// the ellipsoid scaled by (1 + margin / smallest semi-axis); for the
// Evans-Fung cell it is the oblate spheroid of least volume whose support
// function exceeds the cell's plus the margin in every direction.
// Containment of convex bodies is an inequality of support functions, and a
// body's support function is that of its convex hull, so the spheroid
// contains the convex hull of the cell grown by the margin: two cells whose
// spheroids do not overlap are at least twice the margin apart.
#include <array>
#include <vector>

#include "capsflow/core/vec3.hpp"

namespace capsflow::packing {

struct Shape {
  enum class Kind { ellipsoid, revolution };
  Kind kind = Kind::ellipsoid;
  Vec3 axes{1, 1, 1};  // ellipsoid: semi-axes along body x, y, z [a]
  // revolution about body z, mirror-symmetric in z = 0: points (r, z >= 0)
  // of the upper meridian from the axis to the rim [a].
  std::vector<std::array<double, 2>> profile;
  double volume = 0;  // [a^3]
  double chord_margin = 0;  // revolution: added to the support for the chords between profile points [a]
  // revolution: the profile points no other one dominates (r' >= r and z' >= z), the only ones
  // the support can come from (bodies.cpp); derived from the profile by revolution_shape, the one
  // way to build a revolution body.
  std::vector<std::array<double, 2>> front;

  // max over the shape of x . n for a unit vector n in the body frame [a]
  // (for the revolution: over the profile points, plus chord_margin).
  double support(const Vec3& n) const;
  // Largest distance of the shape from its centroid [a].
  double radius() const;
  // Semi-axes (body frame) of an ellipsoid containing the shape grown by
  // `margin` >= 0 in every direction (its Minkowski sum with a ball) [a].
  Vec3 bounding_ellipsoid(double margin) const;
};

Shape sphere_shape();                    // radius 1
Shape ellipsoid_shape(const Vec3& axes);
// A body of revolution from its upper meridian (see Shape::profile) [a], the margin added for the
// chords between the points [a] and its volume [a^3]; computes Shape::front.
Shape revolution_shape(std::vector<std::array<double, 2>> profile, double chord_margin, double volume);
// Evans-Fung cell with rim radius R0, symmetry axis body z (mesh/shapes.hpp).
Shape evans_fung_shape(double R0);

}  // namespace capsflow::packing
