#pragma once
// Per-element, per-quadrature-point stencils: the weights that give x, x_1,
// x_2, x_11, x_12, x_22 of the limit surface as linear combinations of the
// control points. They depend only on the topology, so they are computed once
// and every step evaluates the surface as a gather over flat arrays.
#include <array>
#include <vector>

#include "capsflow/core/vec3.hpp"
#include "capsflow/mesh/tri_mesh.hpp"
#include "capsflow/subdivision/limit_evaluation.hpp"
#include "capsflow/subdivision/quadrature.hpp"

namespace capsflow::subdivision {

class SurfaceStencils {
 public:
  SurfaceStencils(const mesh::TriMesh& mesh, Evaluation mode, Quadrature quadrature = Quadrature::barycentre);

  int element_count() const { return elements_; }
  int points_per_element() const { return static_cast<int>(rule_.size()); }
  int point_count() const { return elements_ * points_per_element(); }
  // Parametric quadrature weight of point p (sum over an element: 1/2);
  // the surface weight is this times J = |a1 x a2|.
  double weight(int p) const { return rule_[p % points_per_element()].weight; }
  Evaluation mode() const { return mode_; }
  Quadrature quadrature() const { return quadrature_; }
  // Elements that needed local subdivision (irregular, and in modified_loop
  // mode also those with an extraordinary vertex among their 12 points).
  int subdivided_elements() const { return subdivided_; }

  // Control points of point p and their 6 weights each (x, x_1, x_2, x_11, x_12, x_22).
  int begin(int p) const { return offset_[p]; }
  int end(int p) const { return offset_[p + 1]; }
  const std::vector<int>& vertices() const { return vertex_; }
  const std::vector<double>& weights() const { return weight_; }  // 6 per entry
  // The stencils transposed: the entries k with vertices()[k] == v are
  // vertex_entries()[vertex_offsets()[v] .. vertex_offsets()[v + 1]), in increasing k. A sum
  // over them in that order is the one a scatter over the points in order makes, bit for bit,
  // and each vertex's sum is then one thread's (membrane/forces.cpp, the volume gradient).
  int vertex_count() const { return static_cast<int>(vertex_offset_.size()) - 1; }
  const std::vector<int>& vertex_offsets() const { return vertex_offset_; }
  const std::vector<int>& vertex_entries() const { return vertex_entry_; }

  // Jets at every quadrature point (threaded; `out` is resized once).
  void evaluate(const std::vector<Vec3>& control, std::vector<SurfaceJet>& out) const;
  SurfaceJet evaluate_point(const std::vector<Vec3>& control, int p) const;
  // x, a1 and a2 of point p only (the second derivatives left 0): half the arithmetic, for what
  // needs no curvature (volume, its gradient, normals). The same bits as evaluate_point's.
  SurfaceJet evaluate_point_first(const std::vector<Vec3>& control, int p) const;

 private:
  Evaluation mode_;
  Quadrature quadrature_;
  std::vector<QuadraturePoint> rule_;
  int elements_ = 0, subdivided_ = 0;
  std::vector<int> offset_, vertex_;
  std::vector<double> weight_;
  std::vector<int> vertex_offset_, vertex_entry_;  // the transpose (topology only: shared with the table)
};

}  // namespace capsflow::subdivision
