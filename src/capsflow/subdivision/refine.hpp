#pragma once
// One global Loop subdivision step of a closed mesh: connectivity split 1 -> 4
// (mesh/split.hpp numbering) and new positions from the rules.
#include "capsflow/mesh/tri_mesh.hpp"
#include "capsflow/subdivision/loop_rules.hpp"

namespace capsflow::subdivision {

mesh::TriMesh loop_refine(const mesh::TriMesh& mesh, Rules rules);

// A mesh where no edge joins two extraordinary vertices, as the modified
// rules and the paper's patches need: the mesh itself if that already holds,
// else one step of original Loop refinement (which keeps the original Loop
// limit surface and leaves every extraordinary vertex among regular ones).
mesh::TriMesh separate_extraordinary_vertices(const mesh::TriMesh& mesh);

}  // namespace capsflow::subdivision
