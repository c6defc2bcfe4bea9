#pragma once
// Control meshes with extraordinary vertices of chosen valences, for tests.
#include <cmath>
#include <numbers>
#include <random>

#include "capsflow/mesh/tri_mesh.hpp"
#include "capsflow/subdivision/refine.hpp"

namespace capsflow::test_meshes {

// Double pyramid over an n-gon: two apices of valence n, n equator vertices
// of valence 4, refined once (original Loop) so that no edge joins two
// extraordinary vertices.
inline mesh::TriMesh bipyramid(int n) {
  mesh::TriMesh m;
  m.vertices.push_back({0, 0, 1});
  m.vertices.push_back({0, 0, -1});
  for (int k = 0; k < n; ++k)
    m.vertices.push_back({std::cos(2 * std::numbers::pi * k / n), std::sin(2 * std::numbers::pi * k / n), 0});
  for (int k = 0; k < n; ++k) {
    const int a = 2 + k, b = 2 + (k + 1) % n;
    m.faces.push_back({a, b, 0});
    m.faces.push_back({b, a, 1});
  }
  return subdivision::separate_extraordinary_vertices(m);
}

// Tetrahedron refined once: four vertices of valence 3.
inline mesh::TriMesh tetrahedron() {
  mesh::TriMesh m;
  m.vertices = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  m.faces = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  return subdivision::separate_extraordinary_vertices(m);
}

// Stretch anisotropically and jitter, so that no symmetry hides an error.
inline mesh::TriMesh distort(mesh::TriMesh m, double jitter, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-jitter, jitter);
  for (auto& p : m.vertices) p = Vec3{p.x, 0.6 * p.y, 1.3 * p.z} + Vec3{d(rng), d(rng), d(rng)};
  return m;
}

// The face list with face f rotated (cyclically) so that vertex v comes first.
inline std::vector<mesh::Face> rotate_to(std::vector<mesh::Face> faces, int f, int v) {
  auto F = faces[f];
  for (int r = 0; r < 3; ++r)
    if (F[r] == v) faces[f] = {F[r], F[(r + 1) % 3], F[(r + 2) % 3]};
  return faces;
}

}  // namespace capsflow::test_meshes
