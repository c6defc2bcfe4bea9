#pragma once
// Shape quality of the triangles of a control mesh: the smallest and largest
// corner angle and the aspect ratio R / (2 r) (circumradius over twice the
// inradius), which is 1 for an equilateral triangle and grows without bound as
// a triangle degenerates. Mapping a geodesic sphere onto a non-spherical shape
// (the Evans-Fung cell, a flat ellipsoid) stretches its triangles; these
// numbers say by how much (docs/rbc.md).
#include <vector>

#include "capsflow/mesh/tri_mesh.hpp"

namespace capsflow::mesh {

struct MeshQuality {
  double min_angle = 0, max_angle = 0;  // corner angles [rad]
  double max_aspect_ratio = 0;          // R / (2 r), 1 for equilateral
  double mean_aspect_ratio = 0;         // over the faces
};

// R / (2 r) = abc (a + b + c) / (16 A^2) of the triangle with corners p, q, s.
double aspect_ratio(const Vec3& p, const Vec3& q, const Vec3& s);
MeshQuality mesh_quality(const std::vector<Face>& faces, const std::vector<Vec3>& x);

}  // namespace capsflow::mesh
