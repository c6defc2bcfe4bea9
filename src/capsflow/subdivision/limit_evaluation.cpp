#include "capsflow/subdivision/limit_evaluation.hpp"

#include <algorithm>
#include <stdexcept>
#include <unordered_map>

#include "capsflow/mesh/split.hpp"
#include "capsflow/subdivision/box_spline.hpp"
#include "capsflow/subdivision/patch.hpp"

namespace capsflow::subdivision {

using mesh::Face;
using mesh::Topology;

Rules rules_of(Evaluation mode) { return mode == Evaluation::loop ? Rules::original : Rules::modified; }

SurfaceJet evaluate_jet(const PointStencil& s, const std::vector<Vec3>& control) {
  SurfaceJet j;
  for (std::size_t k = 0; k < s.vertices.size(); ++k) accumulate(j, control[s.vertices[k]], s.weights[k].data());
  return j;
}

bool has_adjacent_extraordinary_vertices(const Topology& t) {
  for (int v = 0; v < t.vertex_count(); ++v) {
    if (t.valence(v) == 6) continue;
    for (int w : t.ring(v))
      if (t.valence(w) != 6) return true;
  }
  return false;
}

namespace {

// Rings of a patch kept around the element at every level: the 12-point
// patch needs 2, each subdivision step's stencils one more, the modified edge
// rule the extraordinary vertex's ring. Validity flags catch a shortfall.
constexpr int kept_rings = 4;
// Each step multiplies second derivatives by 4 and their round-off with
// them: past 18 steps (a point within 2^-18 of an extraordinary vertex, in
// the element's coordinates) the curvature would be noise.
constexpr int max_depth = 18;

// A piece of a (possibly refined) mesh whose vertices are linear
// combinations of m original control points.
struct LocalMesh {
  std::vector<Face> faces;
  std::vector<std::vector<double>> coeff;  // per vertex, m weights
  std::vector<int> valence;                // valence in the full refined mesh
  std::vector<char> valid;                 // coefficients known exactly
  int target = 0;                          // face holding the point
};

bool stop_here(Evaluation mode, const Topology& t, const LocalMesh& L) {
  const Face& f = L.faces[L.target];
  const bool corners_regular = L.valence[f[0]] == 6 && L.valence[f[1]] == 6 && L.valence[f[2]] == 6;
  if (mode != Evaluation::modified_loop || !corners_regular) return corners_regular;
  const auto p = regular_patch(t, f);
  if (!p) return false;  // cannot tell yet: refine and look again
  return std::all_of(p->begin(), p->end(), [&](int v) { return L.valence[v] == 6; });
}

// Vertices within `rings` edges of the target face's corners, and the faces
// they span, renumbered.
LocalMesh prune(const LocalMesh& L, const Topology& t, int rings) {
  const int nv = static_cast<int>(L.coeff.size());
  std::vector<int> dist(static_cast<std::size_t>(nv), -1);
  std::vector<int> frontier(L.faces[L.target].begin(), L.faces[L.target].end());
  for (int v : frontier) dist[v] = 0;
  for (int r = 1; r <= rings; ++r) {
    std::vector<int> next;
    for (int v : frontier)
      for (int w : t.ring(v))
        if (dist[w] < 0) {
          dist[w] = r;
          next.push_back(w);
        }
    frontier = std::move(next);
  }
  LocalMesh out;
  std::vector<int> index(static_cast<std::size_t>(nv), -1);
  for (int v = 0; v < nv; ++v)
    if (dist[v] >= 0) {
      index[v] = static_cast<int>(out.coeff.size());
      out.coeff.push_back(L.coeff[v]);
      out.valence.push_back(L.valence[v]);
      out.valid.push_back(L.valid[v]);
    }
  for (std::size_t f = 0; f < L.faces.size(); ++f) {
    const Face& g = L.faces[f];
    if (index[g[0]] < 0 || index[g[1]] < 0 || index[g[2]] < 0) continue;
    if (static_cast<int>(f) == L.target) out.target = static_cast<int>(out.faces.size());
    out.faces.push_back({index[g[0]], index[g[1]], index[g[2]]});
  }
  return out;
}

void axpy(std::vector<double>& y, double a, const std::vector<double>& x) {
  for (std::size_t i = 0; i < y.size(); ++i) y[i] += a * x[i];
}

// One subdivision step of the local mesh (coefficients and validity).
LocalMesh refine(const LocalMesh& L, const Topology& t, Rules rules, int child) {
  const int nv = static_cast<int>(L.coeff.size());
  const std::size_t m = L.coeff[0].size();
  const auto split = mesh::split_connectivity(L.faces, nv);
  LocalMesh out;
  out.faces = split.faces;
  out.target = 4 * L.target + child;
  out.coeff.assign(static_cast<std::size_t>(nv) + split.edges.size(), std::vector<double>(m, 0.0));
  out.valence = L.valence;
  out.valence.resize(out.coeff.size(), 6);  // new edge vertices are regular
  out.valid.assign(out.coeff.size(), 0);

  const auto ring_known = [&](int v) {
    if (!L.valid[v] || !t.is_interior(v) || t.valence(v) != L.valence[v]) return false;
    for (int w : t.ring(v))
      if (!L.valid[w]) return false;
    return true;
  };
  for (int v = 0; v < nv; ++v) {
    if (!ring_known(v)) continue;
    const VertexMasks mk = vertex_masks(rules, L.valence[v]);
    axpy(out.coeff[v], mk.alpha, L.coeff[v]);
    for (int w : t.ring(v)) axpy(out.coeff[v], mk.beta, L.coeff[w]);
    out.valid[v] = 1;
  }
  for (std::size_t e = 0; e < split.edges.size(); ++e) {
    const int a = split.edges[e][0], b = split.edges[e][1];
    auto& c = out.coeff[static_cast<std::size_t>(nv) + e];
    const bool ev_a = L.valence[a] != 6, ev_b = L.valence[b] != 6;
    if (rules == Rules::modified && (ev_a || ev_b)) {
      if (ev_a && ev_b)
        throw std::domain_error("modified Loop rules: an edge joins two extraordinary vertices; refine the mesh once first");
      const int ev = ev_a ? a : b, other = ev_a ? b : a;
      if (!ring_known(ev)) continue;
      const VertexMasks mk = vertex_masks(rules, L.valence[ev]);
      const auto ring = t.ring(ev);
      const int n = static_cast<int>(ring.size());
      int k = 0;
      while (ring[k] != other) ++k;
      axpy(c, 1.0 - mk.lambda0, L.coeff[ev]);
      for (int i = 0; i < n; ++i) axpy(c, mk.gamma[((i - k) % n + n) % n], L.coeff[ring[i]]);
    } else {
      const int r = t.opp(a, b), s = t.opp(b, a);
      if (r < 0 || s < 0 || !L.valid[a] || !L.valid[b] || !L.valid[r] || !L.valid[s]) continue;
      axpy(c, 0.375, L.coeff[a]);
      axpy(c, 0.375, L.coeff[b]);
      axpy(c, 0.125, L.coeff[r]);
      axpy(c, 0.125, L.coeff[s]);
    }
    out.valid[static_cast<std::size_t>(nv) + e] = 1;
  }
  return out;
}

// The patch around `face`: vertices within kept_rings of its corners, each
// carrying a unit weight on itself.
LocalMesh initial_patch(const Topology& topo, const std::vector<Face>& faces, int face, std::vector<int>& global_of) {
  std::unordered_map<int, int> local;
  std::vector<int> frontier(faces[face].begin(), faces[face].end());
  for (int v : frontier) local.emplace(v, static_cast<int>(local.size()));
  for (int r = 0; r < kept_rings; ++r) {
    std::vector<int> next;
    for (int v : frontier)
      for (int w : topo.ring(v))
        if (local.emplace(w, static_cast<int>(local.size())).second) next.push_back(w);
    frontier = std::move(next);
  }
  const std::size_t m = local.size();
  LocalMesh L;
  global_of.assign(m, -1);
  for (const auto& [g, l] : local) global_of[l] = g;
  L.coeff.assign(m, std::vector<double>(m, 0.0));
  L.valence.resize(m);
  L.valid.assign(m, 1);
  for (std::size_t l = 0; l < m; ++l) {
    L.coeff[l][l] = 1.0;
    L.valence[l] = topo.valence(global_of[l]);
  }
  // Faces spanned by the kept vertices (each found from its corner of least index).
  for (std::size_t l = 0; l < m; ++l) {
    const int g = global_of[l];
    for (int w : topo.ring(g)) {
      const int f = topo.face_of(g, w);
      const Face& tri = faces[f];
      if (std::min({tri[0], tri[1], tri[2]}) != g) continue;
      auto a = local.find(tri[0]), b = local.find(tri[1]), c = local.find(tri[2]);
      if (a == local.end() || b == local.end() || c == local.end()) continue;
      if (f == face) L.target = static_cast<int>(L.faces.size());
      L.faces.push_back({a->second, b->second, c->second});
    }
  }
  return L;
}

PointStencil box_spline_stencil(const std::array<int, 12>& patch, double v, double w, double factor,
                                const std::vector<std::vector<double>>* coeff, const std::vector<int>* global_of) {
  const BoxSplineValues b = box_spline(v, w);
  const double f1 = factor, f2 = factor * factor;
  PointStencil s;
  if (!coeff) {
    for (int i = 0; i < 12; ++i) {
      s.vertices.push_back(patch[i]);
      s.weights.push_back({b.N[i], f1 * b.Nv[i], f1 * b.Nw[i], f2 * b.Nvv[i], f2 * b.Nvw[i], f2 * b.Nww[i]});
    }
    return s;
  }
  const std::size_t m = (*coeff)[0].size();
  std::vector<std::array<double, 6>> acc(m, std::array<double, 6>{});
  for (int i = 0; i < 12; ++i) {
    const auto& c = (*coeff)[patch[i]];
    const double d[6] = {b.N[i], f1 * b.Nv[i], f1 * b.Nw[i], f2 * b.Nvv[i], f2 * b.Nvw[i], f2 * b.Nww[i]};
    for (std::size_t j = 0; j < m; ++j)
      if (c[j] != 0.0)
        for (int k = 0; k < 6; ++k) acc[j][k] += d[k] * c[j];
  }
  for (std::size_t j = 0; j < m; ++j) {
    if (std::all_of(acc[j].begin(), acc[j].end(), [](double x) { return x == 0.0; })) continue;
    s.vertices.push_back((*global_of)[j]);
    s.weights.push_back(acc[j]);
  }
  return s;
}

}  // namespace

PointStencil limit_stencil(const Topology& topo, const std::vector<Face>& faces, int face, double v, double w,
                           Evaluation mode) {
  if (face < 0 || face >= static_cast<int>(faces.size())) throw std::out_of_range("limit_stencil: no such face");
  // Fast path: the element is its own box spline.
  {
    const Face& f = faces[face];
    const auto patch = regular_patch(topo, f);
    bool done = topo.valence(f[0]) == 6 && topo.valence(f[1]) == 6 && topo.valence(f[2]) == 6;
    if (done && mode == Evaluation::modified_loop)
      done = std::all_of(patch->begin(), patch->end(), [&](int p) { return topo.valence(p) == 6; });
    if (done) return box_spline_stencil(*patch, v, w, 1.0, nullptr, nullptr);
  }
  std::vector<int> global_of;
  LocalMesh L = initial_patch(topo, faces, face, global_of);
  const Rules rules = rules_of(mode);
  double factor = 1.0;
  for (int depth = 1; depth <= max_depth; ++depth) {
    const auto child = mesh::locate_child(v, w);
    const Topology t = Topology::open(L.faces, static_cast<int>(L.coeff.size()));
    L = refine(L, t, rules, child.child);
    v = child.v;
    w = child.w;
    factor *= child.factor;
    const Topology tr = Topology::open(L.faces, static_cast<int>(L.coeff.size()));
    L = prune(L, tr, kept_rings);
    const Topology tp = Topology::open(L.faces, static_cast<int>(L.coeff.size()));
    if (!stop_here(mode, tp, L)) continue;
    const auto patch = regular_patch(tp, L.faces[L.target]);
    if (!patch || !std::all_of(patch->begin(), patch->end(), [&](int p) { return L.valid[p] != 0; }))
      throw std::logic_error("limit_stencil: local patch too small (internal error)");
    PointStencil s = box_spline_stencil(*patch, v, w, factor, &L.coeff, &global_of);
    s.depth = depth;
    return s;
  }
  throw std::invalid_argument(
      "limit_stencil: the point lies at or within 2^-18 of an extraordinary vertex, where the recursion would not "
      "end or round-off would dominate the curvature; use the vertex limit masks there");
}

}  // namespace capsflow::subdivision
