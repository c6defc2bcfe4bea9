#include "capsflow/mesh/geodesic.hpp"

#include <cmath>

#include "capsflow/core/error.hpp"
#include "capsflow/mesh/split.hpp"

namespace capsflow::mesh {

namespace {

// Faces of a convex polyhedron with equal edges: every triple of mutually
// adjacent vertices, oriented so that the normal points away from the centre.
std::vector<Face> faces_of_regular_polyhedron(const std::vector<Vec3>& v, double edge) {
  const auto adjacent = [&](int a, int b) { return std::abs(norm(v[a] - v[b]) - edge) < 1e-9 * edge; };
  std::vector<Face> faces;
  const int n = static_cast<int>(v.size());
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      for (int c = b + 1; c < n; ++c) {
        if (!adjacent(a, b) || !adjacent(b, c) || !adjacent(a, c)) continue;
        const bool outward = dot(cross(v[b] - v[a], v[c] - v[a]), v[a] + v[b] + v[c]) > 0;
        faces.push_back(outward ? Face{a, b, c} : Face{a, c, b});
      }
  return faces;
}

void project(std::vector<Vec3>& v, double radius) {
  for (auto& p : v) p = radius * normalized(p);
}

}  // namespace

TriMesh base_polyhedron(Base base) {
  TriMesh m;
  if (base == Base::icosahedron) {
    const double phi = 0.5 * (1.0 + std::sqrt(5.0));
    for (double s : {-1.0, 1.0})
      for (double t : {-1.0, 1.0}) {
        m.vertices.push_back({0, s, t * phi});
        m.vertices.push_back({s, t * phi, 0});
        m.vertices.push_back({t * phi, 0, s});
      }
    m.faces = faces_of_regular_polyhedron(m.vertices, 2.0);
  } else {
    for (int axis = 0; axis < 3; ++axis)
      for (double s : {-1.0, 1.0}) {
        Vec3 p;
        p[axis] = s;
        m.vertices.push_back(p);
      }
    m.faces = faces_of_regular_polyhedron(m.vertices, std::sqrt(2.0));
  }
  project(m.vertices, 1.0);
  return m;
}

TriMesh geodesic_sphere(Base base, int level, double radius, Placement placement) {
  if (level < 0 || level > 9) throw ConfigError("geodesic_sphere: level must be 0 ... 9");
  TriMesh m = base_polyhedron(base);
  for (int k = 0; k < level; ++k) {
    m = split_midpoints(m);
    if (placement == Placement::recursive) project(m.vertices, 1.0);
  }
  project(m.vertices, radius);
  return m;
}

}  // namespace capsflow::mesh
