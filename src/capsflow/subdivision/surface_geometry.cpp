#include "capsflow/subdivision/surface_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace capsflow::subdivision {

PointGeometry point_geometry(const SurfaceJet& j) {
  PointGeometry g;
  g.x = j.x;
  const Vec3 m = cross(j.a1, j.a2);
  g.J = norm(m);
  g.n = m / g.J;
  const double g11 = dot(j.a1, j.a1), g12 = dot(j.a1, j.a2), g22 = dot(j.a2, j.a2);
  const double det = g11 * g22 - g12 * g12;
  const double b11 = dot(j.a11, g.n), b12 = dot(j.a12, g.n), b22 = dot(j.a22, g.n);
  // kappa_m = (1/2) g^{ab} b_ab with g^{-1} = [g22 -g12; -g12 g11] / det.
  g.kappa_m = 0.5 * (g22 * b11 - 2.0 * g12 * b12 + g11 * b22) / det;
  g.gaussian = (b11 * b22 - b12 * b12) / det;
  return g;
}

SurfaceIntegrals integrate(const SurfaceStencils& s, const std::vector<SurfaceJet>& jets) {
  // Positions relative to the mean quadrature point x0: the one-point rule's
  // sum of n dA is not exactly zero, so volume and centroid would otherwise
  // depend on where the capsule is (by ~1e-5 a for a shift of a few a).
  const Vec3 x0 = mean_position(s, jets);
  SurfaceIntegrals r;
  Vec3 first_moment;
  for (int p = 0; p < s.point_count(); ++p) {
    const Vec3 m = cross(jets[p].a1, jets[p].a2);  // n dA per unit parametric area
    const Vec3 x = jets[p].x - x0;
    const double w = s.weight(p);
    r.area += w * norm(m);
    r.volume += w * dot(x, m) / 3.0;                 // V = (1/3) closed-surface integral of x . n
    first_moment += w * 0.5 * Vec3{x.x * x.x * m.x, x.y * x.y * m.y, x.z * x.z * m.z};  // int x_i dV = (1/2) int x_i^2 n_i dA
  }
  r.centroid = x0 + first_moment / r.volume;
  const double sphere_volume = 4.0 / 3.0 * std::numbers::pi * std::pow(r.area / (4.0 * std::numbers::pi), 1.5);
  r.reduced_volume = r.volume / sphere_volume;
  return r;
}

std::vector<Vec3> volume_gradient(const SurfaceStencils& s, const std::vector<SurfaceJet>& jets, int vertex_count) {
  std::vector<Vec3> g(static_cast<std::size_t>(vertex_count));
  volume_gradient(s, jets, Vec3{}, g);
  return g;
}

Vec3 mean_position(const SurfaceStencils& s, const std::vector<SurfaceJet>& jets) {
  Vec3 x0;
  for (int p = 0; p < s.point_count(); ++p) x0 += jets[p].x;
  return x0 / static_cast<double>(s.point_count());
}

namespace {

// The terms of dV/dx_I at point p (docs/method.md §9), positions relative to `origin`, and the
// term of one stencil entry (weights N): the one expression both forms below use, so that they
// give the same bits.
struct VolumeTerms {
  Vec3 m, t1, t2;
  double w;
};
VolumeTerms volume_terms(const SurfaceStencils& s, const SurfaceJet& j, const Vec3& origin, int p) {
  const Vec3 x = j.x - origin;
  return {cross(j.a1, j.a2), cross(j.a2, x), cross(x, j.a1), s.weight(p) / 3.0};
}
Vec3 entry_term(const VolumeTerms& t, const double* N) { return t.w * (N[0] * t.m + N[1] * t.t1 + N[2] * t.t2); }

}  // namespace

// The serial form: a scatter over the points in order (no buffer, safe inside a parallel region
// or a loop over capsules); the gathered form below gives the same bits.
void volume_gradient(const SurfaceStencils& s, const std::vector<SurfaceJet>& jets, const Vec3& origin,
                     std::vector<Vec3>& g) {
  std::fill(g.begin(), g.end(), Vec3{});
  const auto& verts = s.vertices();
  const auto& wts = s.weights();
  for (int p = 0; p < s.point_count(); ++p) {
    const VolumeTerms t = volume_terms(s, jets[p], origin, p);
    for (int k = s.begin(p); k < s.end(p); ++k) g[verts[k]] += entry_term(t, &wts[6 * static_cast<std::size_t>(k)]);
  }
}

void volume_gradient(const SurfaceStencils& s, const std::vector<SurfaceJet>& jets, const Vec3& origin,
                     std::vector<Vec3>& g, std::vector<Vec3>& entries) {
  const auto& wts = s.weights();
  const int np = s.point_count();
#pragma omp for schedule(static)
  for (int p = 0; p < np; ++p) {
    const VolumeTerms t = volume_terms(s, jets[p], origin, p);
    for (int k = s.begin(p); k < s.end(p); ++k) entries[k] = entry_term(t, &wts[6 * static_cast<std::size_t>(k)]);
  }
  const auto& offsets = s.vertex_offsets();
  const auto& list = s.vertex_entries();
  const int nv = static_cast<int>(g.size());
#pragma omp for schedule(static)
  for (int v = 0; v < nv; ++v) {
    Vec3 sum;  // from 0 in entry order: the bits of g[v] += ... over the points in order
    for (int i = offsets[v]; i < offsets[v + 1]; ++i) sum += entries[list[i]];
    g[v] = sum;
  }
}

namespace {

// True if an extraordinary vertex lies within two rings of regular vertex v,
// i.e. among the points whose modified rules feed v's subdivision.
bool near_extraordinary(const mesh::Topology& topo, int v) {
  for (int w : topo.ring(v)) {
    if (topo.valence(w) != 6) return true;
    for (int x : topo.ring(w))
      if (topo.valence(x) != 6) return true;
  }
  return false;
}

}  // namespace

VertexLimits vertex_limits(const mesh::Topology& topo, const std::vector<mesh::Face>& faces,
                           const std::vector<Vec3>& control, Evaluation mode) {
  VertexLimits out;
  const int nv = topo.vertex_count();
  out.position.resize(static_cast<std::size_t>(nv));
  out.normal.resize(static_cast<std::size_t>(nv));
  const Rules rules = rules_of(mode);
  std::vector<mesh::Face> rotated = faces;  // incident faces turned so that the vertex comes first
  for (int v = 0; v < nv; ++v) {
    const auto ring = topo.ring(v);
    const int n = static_cast<int>(ring.size());
    if (mode == Evaluation::modified_loop && n == 6 && near_extraordinary(topo, v)) {
      const int f = topo.face_of(v, ring[0]);
      rotated[f] = {v, ring[0], topo.opp(v, ring[0])};
      const SurfaceJet j = evaluate_jet(limit_stencil(topo, rotated, f, 0.0, 0.0, mode), control);
      rotated[f] = faces[f];
      out.position[v] = j.x;
      out.normal[v] = normalized(cross(j.a1, j.a2));
      continue;
    }
    const LimitMask lm = limit_mask(rules, n);
    Vec3 x = lm.l0 * control[v], t1, t2;
    for (int k = 0; k < n; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / n;
      x += lm.l1 * control[ring[k]];
      t1 += std::cos(phi) * control[ring[k]];  // tangent masks: ring counter-clockwise, so t1 x t2 is outward
      t2 += std::sin(phi) * control[ring[k]];
    }
    out.position[v] = x;
    out.normal[v] = normalized(cross(t1, t2));
  }
  return out;
}

VertexCurvatureStencils::VertexCurvatureStencils(const mesh::Topology& topo, const std::vector<mesh::Face>& faces,
                                                 Evaluation mode) {
  const int nv = topo.vertex_count();
  first_.reserve(static_cast<std::size_t>(nv) + 1);
  first_.push_back(0);
  std::vector<mesh::Face> rotated = faces;  // incident faces turned so that the vertex comes first
  const double near = std::pow(2.0, -14);
  for (int v = 0; v < nv; ++v) {
    const auto ring = topo.ring(v);
    const bool regular = ring.size() == 6;
    const std::size_t uses = regular ? 1 : ring.size();  // one corner suffices where the surface is C2
    for (std::size_t k = 0; k < uses; ++k) {
      const int f = topo.face_of(v, ring[k]);
      rotated[f] = {v, ring[k], topo.opp(v, ring[k])};
      const double s = regular ? 0.0 : near;
      stencils_.push_back(limit_stencil(topo, rotated, f, s, s, mode));
      rotated[f] = faces[f];
    }
    first_.push_back(static_cast<int>(stencils_.size()));
  }
}

VertexCurvatures VertexCurvatureStencils::evaluate(const std::vector<Vec3>& control) const {
  const int nv = vertex_count();
  VertexCurvatures out{std::vector<double>(static_cast<std::size_t>(nv)), std::vector<double>(static_cast<std::size_t>(nv))};
  for (int v = 0; v < nv; ++v) {
    const double uses = static_cast<double>(first_[v + 1] - first_[v]);
    for (int k = first_[v]; k < first_[v + 1]; ++k) {
      const PointGeometry g = point_geometry(evaluate_jet(stencils_[k], control));
      out.kappa_m[v] += g.kappa_m / uses;
      out.gaussian[v] += g.gaussian / uses;
    }
  }
  return out;
}

VertexCurvatures vertex_curvatures(const mesh::Topology& topo, const std::vector<mesh::Face>& faces,
                                   const std::vector<Vec3>& control, Evaluation mode) {
  return VertexCurvatureStencils(topo, faces, mode).evaluate(control);
}

}  // namespace capsflow::subdivision
