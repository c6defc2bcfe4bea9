// mesh::vertex_normals: unit, outward, and radial on a sphere to the mesh's resolution. Catches
// inward normals (a reversed cross product), unnormalised ones, and a face's normal added to the
// wrong vertices.
#include "capsflow/mesh/vertex_normals.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "capsflow/mesh/geodesic.hpp"

using namespace capsflow;

TEST(VertexNormals, AreUnitOutwardAndRadialOnASphere) {
  for (int level : {2, 4}) {
    const mesh::TriMesh m = mesh::geodesic_sphere(mesh::Base::icosahedron, level, 1.5);
    std::vector<Vec3> n;
    mesh::vertex_normals(m.faces, m.vertices, n);
    ASSERT_EQ(n.size(), m.vertices.size());
    double worst = 0;
    for (std::size_t i = 0; i < n.size(); ++i) {
      EXPECT_NEAR(norm(n[i]), 1.0, 1e-14);
      worst = std::max(worst, std::acos(std::min(1.0, dot(n[i], normalized(m.vertices[i])))));
    }
    EXPECT_LT(worst, level == 2 ? 0.02 : 0.003) << "level " << level;  // symmetric rings: nearly radial
  }
}

TEST(VertexNormals, OfAFlatPatchAreItsNormal) {
  // Two triangles of the square (0,0,0)-(1,1,0), counter-clockwise from +z.
  const std::vector<mesh::Face> faces{{0, 1, 2}, {0, 2, 3}};
  const std::vector<Vec3> x{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  std::vector<Vec3> n;
  mesh::vertex_normals(faces, x, n);
  for (const Vec3& v : n) {
    EXPECT_DOUBLE_EQ(v.x, 0.0);
    EXPECT_DOUBLE_EQ(v.y, 0.0);
    EXPECT_DOUBLE_EQ(v.z, 1.0);
  }
}
