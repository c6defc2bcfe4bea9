#pragma once
// Unit normals at the vertices of a triangle mesh: the sum of the (area-weighted) normals
// (B − A) × (C − A) of the faces around each vertex, normalised. Outward for the mesh convention
// of counter-clockwise faces (mesh/tri_mesh.hpp). Used where a direction at a control point is
// wanted to first order, such as the tangential projection of the jump correction
// (ib/velocity_correction.hpp); the limit surface's normals are not needed there.
#include <span>
#include <vector>

#include "capsflow/core/vec3.hpp"
#include "capsflow/mesh/tri_mesh.hpp"

namespace capsflow::mesh {

// `normals` is resized to x.size() (no allocation once it has that size).
void vertex_normals(std::span<const Face> faces, std::span<const Vec3> x, std::vector<Vec3>& normals);

}  // namespace capsflow::mesh
