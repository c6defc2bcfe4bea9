#pragma once
// Differential geometry of the limit surface (docs/method.md §6) and its
// integrals: area, enclosed volume, centroid.
//
// Sign convention: n = a1 x a2 / |a1 x a2| points outward; the mean curvature
// kappa_m = (1/2) g^{ab} b_ab is then -1/R on a sphere of radius R. H = -kappa_m
// is the "positive for a sphere" mean curvature reported to users.
#include <vector>

#include "capsflow/core/vec3.hpp"
#include "capsflow/mesh/tri_mesh.hpp"
#include "capsflow/subdivision/stencils.hpp"

namespace capsflow::subdivision {

struct PointGeometry {
  Vec3 x, n;             // position [a], outward unit normal
  double J;              // |a1 x a2|, area per unit parametric area [a^2]
  double kappa_m;        // mean curvature, -1/R on a sphere [1/a]
  double gaussian;       // Gaussian curvature [1/a^2]
};

PointGeometry point_geometry(const SurfaceJet& jet);

struct SurfaceIntegrals {
  double area = 0;       // [a^2]
  double volume = 0;     // enclosed, from the divergence theorem, relative to the mean point [a^3]
  Vec3 centroid;         // of the enclosed volume [a]
  double reduced_volume = 0;  // V / ((4 pi / 3) (A / 4 pi)^(3/2)); 1 for a sphere
};

SurfaceIntegrals integrate(const SurfaceStencils& stencils, const std::vector<SurfaceJet>& jets);

// dV/dx_I of the one-point-rule enclosed volume (docs/method.md §9): with
// m = a1 x a2, dV/dx_I = sum_p w [N m + N_,1 (a2 x x) + N_,2 (x x a1)] / 3.
// Not exactly translation invariant (the discrete volume is not); for
// diagnostics and static pressure balances.
std::vector<Vec3> volume_gradient(const SurfaceStencils& stencils, const std::vector<SurfaceJet>& jets, int vertex_count);
// The same into `g` (sized to the vertex count; no allocation) with the positions taken relative
// to `origin`: relative to mean_position() it is the gradient of integrate().volume up to the
// term from moving that mean point, which the one-point rule's sum of n dA (~1e-5 of the area)
// makes negligible.
void volume_gradient(const SurfaceStencils& stencils, const std::vector<SurfaceJet>& jets, const Vec3& origin,
                     std::vector<Vec3>& g);
// The same with the stencil entries' terms in `entries` (sized to stencils.vertices(); no
// allocation), gathered per vertex (stencils.vertex_entries()): the same bits as the scatter, for
// any thread count. Its two loops are work-shared (omp for): called inside a parallel region
// every thread must call it, with the same shared `g` and `entries`, and it ends with the gradient
// complete on all of them; outside one it runs on the calling thread. Not inside another
// work-shared loop (the overload above is for that).
void volume_gradient(const SurfaceStencils& stencils, const std::vector<SurfaceJet>& jets, const Vec3& origin,
                     std::vector<Vec3>& g, std::vector<Vec3>& entries);
// The mean of the quadrature-point positions [a] (the origin of integrate()).
Vec3 mean_position(const SurfaceStencils& stencils, const std::vector<SurfaceJet>& jets);

// Limit positions and outward normals at the control vertices of the surface
// of the given mode. From the limit masks (docs/method.md §3.3) where they are
// exact: every vertex for loop and paper, extraordinary vertices for all
// modes. In modified_loop mode a regular vertex near an extraordinary one is
// not covered by the regular mask (the modified edge rule reaches it), so it
// is evaluated exactly at the corner of an incident element instead.
struct VertexLimits {
  std::vector<Vec3> position, normal;
};
VertexLimits vertex_limits(const mesh::Topology& topo, const std::vector<mesh::Face>& faces,
                           const std::vector<Vec3>& control, Evaluation mode);

// Mean (kappa_m) and Gaussian curvature of the limit surface at the control
// vertices. Regular vertices: the exact value at the corner of an incident
// element (the recursion ends there). Extraordinary vertices: the curvature
// is only a limit (bounded for modified Loop, n >= 4; umbilic-or-divergent
// cases for original Loop, docs/subdivision.md), so the value reported is
// the mean over the incident elements at 2^-14 from the vertex.
struct VertexCurvatures {
  std::vector<double> kappa_m, gaussian;
};
VertexCurvatures vertex_curvatures(const mesh::Topology& topo, const std::vector<mesh::Face>& faces,
                                   const std::vector<Vec3>& control, Evaluation mode);

// The stencils vertex_curvatures evaluates, built once: they depend on the connectivity and the
// scheme only, and building them (a local subdivision recursion at every vertex near an
// extraordinary one) costs far more than evaluating them (measured: 17 s of a 74-cell snapshot
// when rebuilt for every snapshot). evaluate() gives vertex_curvatures' result bitwise.
class VertexCurvatureStencils {
 public:
  VertexCurvatureStencils(const mesh::Topology& topo, const std::vector<mesh::Face>& faces, Evaluation mode);
  VertexCurvatures evaluate(const std::vector<Vec3>& control) const;
  int vertex_count() const { return static_cast<int>(first_.size()) - 1; }

 private:
  std::vector<PointStencil> stencils_;  // vertex v: stencils_[first_[v]] .. stencils_[first_[v + 1] - 1]
  std::vector<int> first_;
};

}  // namespace capsflow::subdivision
