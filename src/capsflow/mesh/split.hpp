#pragma once
// Uniform 1 -> 4 refinement of a triangle mesh's connectivity.
//
// Face f = (A, B, C) with edge vertices ab, bc, ca becomes the four faces
//   4f + 0 = (A, ab, ca)    corner A
//   4f + 1 = (ab, B, bc)    corner B
//   4f + 2 = (ca, bc, C)    corner C
//   4f + 3 = (bc, ca, ab)   middle, rotated by 180 degrees
// all counter-clockwise like the parent. Old vertices keep their indices; the
// new edge vertices follow. In the parent's coordinates (v, w) the children's
// are (2v, 2w), (2v - 1, 2w), (2v, 2w - 1) and (1 - 2v, 1 - 2w): factors +2,
// +2, +2 and -2 per derivative (the middle one is the paper's sub-patch 2).
#include <array>
#include <vector>

#include "capsflow/mesh/tri_mesh.hpp"

namespace capsflow::mesh {

struct SplitConnectivity {
  std::vector<Face> faces;                 // 4 per parent face, in the order above
  std::vector<std::array<int, 2>> edges;   // endpoints of new vertex vertex_count + i
  std::vector<std::array<int, 3>> edge_vertex_of_face;  // per parent face: ab, bc, ca
};

SplitConnectivity split_connectivity(const std::vector<Face>& faces, int vertex_count);

// The child of a face that contains parametric point (v, w), and the point's
// coordinates in that child. Ties go to the corners, then to the middle.
struct ChildPoint {
  int child;     // 0, 1, 2 (corners A, B, C) or 3 (middle)
  double v, w;   // coordinates in the child
  double factor; // d(child coordinate) / d(parent coordinate): +2 or -2
};
ChildPoint locate_child(double v, double w);

// One flat midpoint refinement: new vertices at the edge midpoints.
TriMesh split_midpoints(const TriMesh& mesh);

}  // namespace capsflow::mesh
