#pragma once
// Import of closed genus-0 triangle meshes from OFF and OBJ files. Anything
// that is not one (garbage, polygons, holes, non-manifold edges, flipped
// faces) is an IoError naming the file, the line or the edge.
#include <filesystem>
#include <string_view>

#include "capsflow/mesh/tri_mesh.hpp"

namespace capsflow::mesh {

TriMesh read_off(std::string_view text, const std::string& name);
TriMesh read_obj(std::string_view text, const std::string& name);
// By extension (.off or .obj).
TriMesh read_mesh(const std::filesystem::path& path);

}  // namespace capsflow::mesh
