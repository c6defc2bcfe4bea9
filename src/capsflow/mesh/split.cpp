#include "capsflow/mesh/split.hpp"

#include <unordered_map>

namespace capsflow::mesh {

SplitConnectivity split_connectivity(const std::vector<Face>& faces, int vertex_count) {
  SplitConnectivity s;
  s.faces.reserve(4 * faces.size());
  s.edge_vertex_of_face.reserve(faces.size());
  std::unordered_map<long long, int> edge_index;
  const auto edge_vertex = [&](int a, int b) {
    const long long key = static_cast<long long>(std::min(a, b)) * (1LL << 32) + std::max(a, b);
    auto [it, inserted] = edge_index.try_emplace(key, vertex_count + static_cast<int>(s.edges.size()));
    if (inserted) s.edges.push_back({a, b});
    return it->second;
  };
  for (const Face& f : faces) {
    const int ab = edge_vertex(f[0], f[1]), bc = edge_vertex(f[1], f[2]), ca = edge_vertex(f[2], f[0]);
    s.edge_vertex_of_face.push_back({ab, bc, ca});
    s.faces.push_back({f[0], ab, ca});
    s.faces.push_back({ab, f[1], bc});
    s.faces.push_back({ca, bc, f[2]});
    s.faces.push_back({bc, ca, ab});
  }
  return s;
}

ChildPoint locate_child(double v, double w) {
  const double u = 1.0 - v - w;
  if (u >= 0.5) return {0, 2 * v, 2 * w, 2.0};
  if (v >= 0.5) return {1, 2 * v - 1, 2 * w, 2.0};
  if (w >= 0.5) return {2, 2 * v, 2 * w - 1, 2.0};
  return {3, 1 - 2 * v, 1 - 2 * w, -2.0};
}

TriMesh split_midpoints(const TriMesh& mesh) {
  const auto s = split_connectivity(mesh.faces, static_cast<int>(mesh.vertices.size()));
  TriMesh out;
  out.vertices = mesh.vertices;
  out.vertices.reserve(mesh.vertices.size() + s.edges.size());
  for (const auto& e : s.edges) out.vertices.push_back(0.5 * (mesh.vertices[e[0]] + mesh.vertices[e[1]]));
  out.faces = s.faces;
  return out;
}

}  // namespace capsflow::mesh
