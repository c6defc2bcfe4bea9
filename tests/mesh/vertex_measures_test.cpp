// mesh::vertex_normals: unit, outward, and radial on a sphere to the mesh's resolution;
// mesh::vertex_areas: a third of each face, adding up to the polyhedron's area. Catches inward
// normals (a reversed cross product), unnormalised ones, a face's normal or area given to the
// wrong vertices, and areas that are whole or half faces.
#include "capsflow/mesh/vertex_measures.hpp"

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

TEST(VertexAreas, AreAThirdOfEachFaceAndAddUpToTheArea) {
  // The unit square (0,0,0)-(1,1,0) in two triangles: vertices 0 and 2 touch both (1/3), 1 and 3 one (1/6).
  const std::vector<mesh::Face> faces{{0, 1, 2}, {0, 2, 3}};
  const std::vector<Vec3> x{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  std::vector<double> A;
  mesh::vertex_areas(faces, x, A);
  ASSERT_EQ(A.size(), 4u);
  EXPECT_DOUBLE_EQ(A[0], 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(A[1], 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(A[2], 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(A[3], 1.0 / 6.0);
}
