#pragma once
// Per-vertex measures of a triangle mesh from its faces alone, to first order in the edge length:
// - vertex_normals: the sum of the (area-weighted) normals (B − A) × (C − A) of the faces around
//   each vertex, normalised; outward for the mesh convention of counter-clockwise faces
//   (mesh/tri_mesh.hpp). For the tangential projection of the velocity correction
//   (ib/velocity_correction.hpp), where the limit surface's normals (subdivision::vertex_limits,
//   exact but built per call) are not needed.
// - vertex_areas: a third of the area of each face at the vertex [length^2] (the contact
//   repulsion's traction areas, sim/repulsion.cpp).
// The output is resized to x.size(): no allocation once it has that size.
#include <span>
#include <vector>

#include "capsflow/core/vec3.hpp"
#include "capsflow/mesh/tri_mesh.hpp"

namespace capsflow::mesh {

void vertex_normals(std::span<const Face> faces, std::span<const Vec3> x, std::vector<Vec3>& normals);
void vertex_areas(std::span<const Face> faces, std::span<const Vec3> x, std::vector<double>& area);

}  // namespace capsflow::mesh
