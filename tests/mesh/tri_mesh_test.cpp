// Catches: rings in the wrong order or direction (every subdivision patch
// would be mirrored), wrong opposite-vertex lookups, and broken meshes that
// are accepted: holes, flipped faces, non-manifold edges and vertices,
// several pieces, a torus.
#include "capsflow/mesh/tri_mesh.hpp"

#include <gtest/gtest.h>

#include "capsflow/core/error.hpp"
#include "capsflow/mesh/geodesic.hpp"

using namespace capsflow;
using namespace capsflow::mesh;

namespace {
std::string error_of(const std::vector<Face>& faces, int nv) {
  try {
    Topology t(faces, nv, "test mesh");
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}
const std::vector<Face> tetrahedron{{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
}  // namespace

TEST(Topology, RingsAreCounterClockwiseFromOutside) {
  const TriMesh m = geodesic_sphere(Base::icosahedron, 2);
  const Topology t(m.faces, static_cast<int>(m.vertices.size()));
  for (int v = 0; v < t.vertex_count(); ++v) {
    const auto ring = t.ring(v);
    ASSERT_EQ(static_cast<int>(ring.size()), t.valence(v));
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const int a = ring[k], b = ring[(k + 1) % ring.size()];
      EXPECT_EQ(t.opp(v, a), b) << "face (v, ring[k], ring[k+1]) must exist";
      // Counter-clockwise seen from outside: (a - v) x (b - v) points outward.
      EXPECT_GT(dot(cross(m.vertices[a] - m.vertices[v], m.vertices[b] - m.vertices[v]), m.vertices[v]), 0);
    }
  }
}

TEST(Topology, OppositeVerticesAndFaces) {
  const Topology t(tetrahedron, 4);
  EXPECT_EQ(t.opp(0, 2), 1);
  EXPECT_EQ(t.opp(2, 0), 3);
  EXPECT_EQ(t.face_of(2, 0), 3);
  EXPECT_EQ(t.opp(0, 0), -1);
  for (int v = 0; v < 4; ++v) EXPECT_EQ(t.valence(v), 3);
  EXPECT_EQ(extraordinary_vertex_count(t), 4);
}

TEST(TopologyErrors, Hole) {
  std::vector<Face> f = tetrahedron;
  f.pop_back();
  EXPECT_NE(error_of(f, 4).find("has a hole"), std::string::npos) << error_of(f, 4);
}

TEST(TopologyErrors, FlippedFace) {
  std::vector<Face> f = tetrahedron;
  std::swap(f[1][1], f[1][2]);
  EXPECT_NE(error_of(f, 4).find("inconsistently oriented"), std::string::npos) << error_of(f, 4);
}

TEST(TopologyErrors, NonManifoldEdge) {
  // A third face hanging on edge 0-1 (as 1 -> 0, which the tetrahedron uses once).
  std::vector<Face> f = tetrahedron;
  f.push_back({1, 0, 4});
  EXPECT_NE(error_of(f, 5).find("edge"), std::string::npos) << error_of(f, 5);
}

TEST(TopologyErrors, NonManifoldVertexAndPieces) {
  // Two tetrahedra glued at vertex 0.
  std::vector<Face> f = tetrahedron;
  for (Face g : tetrahedron) {
    for (int& v : g) v = v == 0 ? 0 : v + 3;
    f.push_back(g);
  }
  EXPECT_NE(error_of(f, 7).find("non-manifold"), std::string::npos) << error_of(f, 7);
  // Two separate tetrahedra.
  std::vector<Face> two = tetrahedron;
  for (Face g : tetrahedron) two.push_back({g[0] + 4, g[1] + 4, g[2] + 4});
  EXPECT_NE(error_of(two, 8).find("more than one connected piece"), std::string::npos) << error_of(two, 8);
}

TEST(TopologyErrors, TorusIsNotASphere) {
  // 4 x 4 torus lattice.
  std::vector<Face> f;
  const int n = 4;
  const auto id = [n](int i, int j) { return ((i + n) % n) * n + (j + n) % n; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      f.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      f.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  EXPECT_NE(error_of(f, n * n).find("genus 1"), std::string::npos) << error_of(f, n * n);
}

TEST(TopologyErrors, BadIndicesAndUnusedVertices) {
  EXPECT_NE(error_of({{0, 1, 7}}, 3).find("refers to vertex 7"), std::string::npos);
  EXPECT_NE(error_of({{0, 1, 1}}, 3).find("repeats a vertex"), std::string::npos);
  EXPECT_NE(error_of(tetrahedron, 5).find("vertex 4 is not used"), std::string::npos);
}

TEST(Topology, OpenPatchHasBoundaryVertices) {
  // The fan of faces around vertex 0 of a tetrahedron, without the opposite face.
  const std::vector<Face> fan{{0, 2, 1}, {0, 1, 3}, {0, 3, 2}};
  const Topology t = Topology::open(fan, 4);
  EXPECT_TRUE(t.is_interior(0));
  EXPECT_EQ(t.valence(0), 3);
  EXPECT_FALSE(t.is_interior(1));
}
