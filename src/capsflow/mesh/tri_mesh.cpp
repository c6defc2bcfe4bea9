#include "capsflow/mesh/tri_mesh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>

#include "capsflow/core/error.hpp"

namespace capsflow::mesh {

namespace {

struct HalfEdge {
  int to, third, face;
};

[[noreturn]] void bad(const std::string& what, const std::string& why) {
  throw IoError(fmt::format("{}: {}", what, why));
}

// Orders the outgoing edges of one vertex counter-clockwise: the edge after
// v -> b is v -> third(v -> b), because face (v, b, c) is counter-clockwise.
// Returns false when the edges form more than one fan (a non-manifold vertex).
bool order_ring(std::vector<HalfEdge>& out, bool closed, bool& interior) {
  const auto find = [&](int to) {
    for (std::size_t i = 0; i < out.size(); ++i)
      if (out[i].to == to) return static_cast<int>(i);
    return -1;
  };
  // A boundary vertex starts at the edge that no face precedes.
  std::size_t start = 0;
  interior = true;
  if (!closed) {
    for (std::size_t i = 0; i < out.size(); ++i) {
      const bool preceded = std::any_of(out.begin(), out.end(), [&](const HalfEdge& h) { return h.third == out[i].to; });
      if (!preceded) {
        start = i;
        interior = false;
        break;
      }
    }
  }
  std::vector<HalfEdge> ordered{out[start]};
  while (ordered.size() < out.size()) {
    const int next = find(ordered.back().third);
    if (next < 0) break;  // reached the boundary
    if (out[next].to == ordered.front().to) break;
    ordered.push_back(out[next]);
  }
  if (interior && find(ordered.back().third) < 0) interior = false;
  if (ordered.size() != out.size()) return false;
  out = std::move(ordered);
  return true;
}

}  // namespace

Topology::Topology(const std::vector<Face>& faces, int vertex_count, const std::string& what) {
  build(faces, vertex_count, true, what);
}

Topology Topology::open(const std::vector<Face>& faces, int vertex_count) {
  Topology t;
  t.build(faces, vertex_count, false, "patch");
  return t;
}

void Topology::build(const std::vector<Face>& faces, int vertex_count, bool closed, const std::string& what) {
  face_count_ = static_cast<int>(faces.size());
  std::vector<std::vector<HalfEdge>> out(static_cast<std::size_t>(vertex_count));
  for (int f = 0; f < face_count_; ++f) {
    const Face& t = faces[f];
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || t[k] >= vertex_count)
        bad(what, fmt::format("face {} refers to vertex {}, but there are {} vertices", f, t[k], vertex_count));
    }
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) bad(what, fmt::format("face {} repeats a vertex", f));
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
      for (const auto& h : out[a])
        if (h.to == b)
          bad(what, fmt::format("edge {}->{} is used in the same direction by faces {} and {}: the faces are "
                                "inconsistently oriented or the edge is shared by more than two faces",
                                a, b, h.face, f));
      out[a].push_back({b, c, f});
    }
  }
  if (closed) {
    for (int a = 0; a < vertex_count; ++a) {
      if (out[a].empty()) bad(what, fmt::format("vertex {} is not used by any face", a));
      for (const auto& h : out[a]) {
        const bool twin = std::any_of(out[h.to].begin(), out[h.to].end(), [&](const HalfEdge& g) { return g.to == a; });
        if (!twin) bad(what, fmt::format("edge {}-{} belongs to face {} only: the mesh has a hole (it must be closed)", a, h.to, h.face));
      }
    }
  }
  interior_.assign(static_cast<std::size_t>(vertex_count), 0);
  offset_.assign(static_cast<std::size_t>(vertex_count) + 1, 0);
  for (int v = 0; v < vertex_count; ++v) {
    bool interior = false;
    if (!out[v].empty() && !order_ring(out[v], closed, interior))
      bad(what, fmt::format("vertex {} is non-manifold (its faces form more than one fan)", v));
    interior_[v] = interior ? 1 : 0;
    offset_[v + 1] = offset_[v] + static_cast<int>(out[v].size());
    for (const auto& h : out[v]) {
      nbr_.push_back(h.to);
      third_.push_back(h.third);
      face_.push_back(h.face);
    }
  }
  if (!closed) return;
  // Closed, oriented and manifold so far; now connected and of genus 0.
  std::vector<char> seen(static_cast<std::size_t>(vertex_count), 0);
  std::vector<int> stack{0};
  seen[0] = 1;
  int reached = 1;
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    for (int w : ring(v))
      if (!seen[w]) {
        seen[w] = 1;
        ++reached;
        stack.push_back(w);
      }
  }
  if (reached != vertex_count)
    bad(what, fmt::format("the mesh has more than one connected piece ({} of {} vertices reached)", reached, vertex_count));
  const long euler = static_cast<long>(vertex_count) - static_cast<long>(nbr_.size()) / 2 + face_count_;
  if (euler != 2) bad(what, fmt::format("the surface is not a sphere topologically (Euler characteristic {}, genus {})", euler, (2 - euler) / 2));
}

int Topology::opp(int a, int b) const {
  for (int i = offset_[a]; i < offset_[a + 1]; ++i)
    if (nbr_[i] == b) return third_[i];
  return -1;
}

int Topology::face_of(int a, int b) const {
  for (int i = offset_[a]; i < offset_[a + 1]; ++i)
    if (nbr_[i] == b) return face_[i];
  return -1;
}

int extraordinary_vertex_count(const Topology& topo) {
  int n = 0;
  for (int v = 0; v < topo.vertex_count(); ++v) n += topo.valence(v) != 6 ? 1 : 0;
  return n;
}

}  // namespace capsflow::mesh
