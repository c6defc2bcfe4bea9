#include "capsflow/subdivision/refine.hpp"

#include <stdexcept>

#include "capsflow/mesh/split.hpp"
#include "capsflow/subdivision/limit_evaluation.hpp"

namespace capsflow::subdivision {

mesh::TriMesh loop_refine(const mesh::TriMesh& m, Rules rules) {
  const int nv = static_cast<int>(m.vertices.size());
  const mesh::Topology t(m.faces, nv);
  const auto split = mesh::split_connectivity(m.faces, nv);
  mesh::TriMesh out;
  out.faces = split.faces;
  out.vertices.resize(static_cast<std::size_t>(nv) + split.edges.size());
  for (int v = 0; v < nv; ++v) {
    const VertexMasks mk = vertex_masks(rules, t.valence(v));
    Vec3 x = mk.alpha * m.vertices[v];
    for (int w : t.ring(v)) x += mk.beta * m.vertices[w];
    out.vertices[v] = x;
  }
  for (std::size_t e = 0; e < split.edges.size(); ++e) {
    const int a = split.edges[e][0], b = split.edges[e][1];
    const bool ev_a = t.valence(a) != 6, ev_b = t.valence(b) != 6;
    Vec3 x;
    if (rules == Rules::modified && (ev_a || ev_b)) {
      if (ev_a && ev_b) throw std::domain_error("loop_refine: modified rules on an edge between two extraordinary vertices");
      const int ev = ev_a ? a : b, other = ev_a ? b : a;
      const VertexMasks mk = vertex_masks(rules, t.valence(ev));
      const auto ring = t.ring(ev);
      const int n = static_cast<int>(ring.size());
      int k = 0;
      while (ring[k] != other) ++k;
      x = (1.0 - mk.lambda0) * m.vertices[ev];
      for (int i = 0; i < n; ++i) x += mk.gamma[((i - k) % n + n) % n] * m.vertices[ring[i]];
    } else {
      x = 0.375 * (m.vertices[a] + m.vertices[b]) + 0.125 * (m.vertices[t.opp(a, b)] + m.vertices[t.opp(b, a)]);
    }
    out.vertices[static_cast<std::size_t>(nv) + e] = x;
  }
  return out;
}

mesh::TriMesh separate_extraordinary_vertices(const mesh::TriMesh& m) {
  const mesh::Topology t(m.faces, static_cast<int>(m.vertices.size()));
  return has_adjacent_extraordinary_vertices(t) ? loop_refine(m, Rules::original) : m;
}

}  // namespace capsflow::subdivision
