#include "capsflow/subdivision/stencils.hpp"

#include "capsflow/core/error.hpp"

namespace capsflow::subdivision {

SurfaceStencils::SurfaceStencils(const mesh::TriMesh& mesh, Evaluation mode, Quadrature quadrature)
    : mode_(mode), quadrature_(quadrature), rule_(quadrature_rule(quadrature)), elements_(static_cast<int>(mesh.faces.size())) {
  const mesh::Topology topo(mesh.faces, static_cast<int>(mesh.vertices.size()));
  if (mode != Evaluation::loop && has_adjacent_extraordinary_vertices(topo))
    throw ConfigError("the modified Loop rules need every edge to have a regular end; "
                      "this mesh has an edge between two extraordinary vertices (refine it once)");
  const int np = point_count();
  offset_.reserve(static_cast<std::size_t>(np) + 1);
  offset_.push_back(0);
  for (int e = 0; e < elements_; ++e) {
    bool subdivided = false;
    for (const auto& q : rule_) {
      const PointStencil s = limit_stencil(topo, mesh.faces, e, q.v, q.w, mode);
      subdivided = subdivided || s.depth > 0;
      for (std::size_t j = 0; j < s.vertices.size(); ++j) {
        vertex_.push_back(s.vertices[j]);
        weight_.insert(weight_.end(), s.weights[j].begin(), s.weights[j].end());
      }
      offset_.push_back(static_cast<int>(vertex_.size()));
    }
    subdivided_ += subdivided ? 1 : 0;
  }
  // The transpose: for each vertex its entries, in increasing order.
  const int nv = static_cast<int>(mesh.vertices.size());
  vertex_offset_.assign(static_cast<std::size_t>(nv) + 1, 0);
  for (int v : vertex_) ++vertex_offset_[v + 1];
  for (int v = 0; v < nv; ++v) vertex_offset_[v + 1] += vertex_offset_[v];
  vertex_entry_.resize(vertex_.size());
  std::vector<int> fill(vertex_offset_.begin(), vertex_offset_.end() - 1);
  for (std::size_t k = 0; k < vertex_.size(); ++k) vertex_entry_[fill[vertex_[k]]++] = static_cast<int>(k);
}

SurfaceJet SurfaceStencils::evaluate_point(const std::vector<Vec3>& control, int p) const {
  SurfaceJet j;
  for (int k = offset_[p]; k < offset_[p + 1]; ++k) accumulate(j, control[vertex_[k]], &weight_[6 * static_cast<std::size_t>(k)]);
  return j;
}

SurfaceJet SurfaceStencils::evaluate_point_first(const std::vector<Vec3>& control, int p) const {
  SurfaceJet j;
  for (int k = offset_[p]; k < offset_[p + 1]; ++k) {
    const double* w = &weight_[6 * static_cast<std::size_t>(k)];
    const Vec3& X = control[vertex_[k]];
    j.x += w[0] * X;  // as accumulate() (limit_evaluation.hpp) does for these three
    j.a1 += w[1] * X;
    j.a2 += w[2] * X;
  }
  return j;
}

void SurfaceStencils::evaluate(const std::vector<Vec3>& control, std::vector<SurfaceJet>& out) const {
  out.resize(static_cast<std::size_t>(point_count()));
#pragma omp parallel for schedule(static)
  for (int p = 0; p < point_count(); ++p) out[p] = evaluate_point(control, p);
}

}  // namespace capsflow::subdivision
