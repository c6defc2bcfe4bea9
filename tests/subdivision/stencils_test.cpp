// Catches: precomputed stencils that differ from direct evaluation, results
// that depend on the thread count, wrong quadrature weights, and meshes the
// modified rules cannot handle accepted silently.
#include "capsflow/subdivision/stencils.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>

#include "capsflow/core/error.hpp"
#include "capsflow/subdivision/surface_geometry.hpp"
#include "capsflow/mesh/geodesic.hpp"
#include "test_meshes.hpp"

using namespace capsflow;
using namespace capsflow::subdivision;

TEST(Quadrature, RulesIntegratePolynomialsExactly) {
  // Integral of v^p w^q over the reference triangle: p! q! / (p + q + 2)!.
  const auto exact = [](int p, int q) { return std::tgamma(p + 1) * std::tgamma(q + 1) / std::tgamma(p + q + 3); };
  const std::pair<Quadrature, int> rules[] = {{Quadrature::barycentre, 1}, {Quadrature::three_point, 2}, {Quadrature::six_point, 4}};
  for (const auto& [rule, degree] : rules) {
    const auto pts = quadrature_rule(rule);
    for (int p = 0; p <= degree; ++p)
      for (int q = 0; p + q <= degree; ++q) {
        double s = 0;
        for (const auto& x : pts) s += x.weight * std::pow(x.v, p) * std::pow(x.w, q);
        EXPECT_NEAR(s, exact(p, q), 1e-14) << "degree " << degree << " monomial " << p << "," << q;
      }
  }
}

TEST(SurfaceStencils, EqualDirectEvaluation) {
  const mesh::TriMesh m = test_meshes::distort(mesh::geodesic_sphere(mesh::Base::octahedron, 2), 0.03);
  const mesh::Topology t(m.faces, static_cast<int>(m.vertices.size()));
  for (Quadrature q : {Quadrature::barycentre, Quadrature::six_point}) {
    const SurfaceStencils s(m, Evaluation::modified_loop, q);
    const auto rule = quadrature_rule(q);
    ASSERT_EQ(s.point_count(), static_cast<int>(m.faces.size() * rule.size()));
    std::vector<SurfaceJet> jets;
    s.evaluate(m.vertices, jets);
    for (int p = 0; p < s.point_count(); p += 7) {
      const auto& qp = rule[p % rule.size()];
      const SurfaceJet d = evaluate_jet(limit_stencil(t, m.faces, p / static_cast<int>(rule.size()), qp.v, qp.w, Evaluation::modified_loop), m.vertices);
      EXPECT_EQ(norm(d.x - jets[p].x) + norm(d.a1 - jets[p].a1) + norm(d.a22 - jets[p].a22), 0.0);
    }
  }
}

TEST(SurfaceStencils, BitwiseIdenticalForAnyThreadCount) {
  const mesh::TriMesh m = mesh::geodesic_sphere(mesh::Base::icosahedron, 4);
  const SurfaceStencils s(m, Evaluation::modified_loop);
  std::vector<SurfaceJet> one, two;
  omp_set_num_threads(1);
  s.evaluate(m.vertices, one);
  omp_set_num_threads(2);
  s.evaluate(m.vertices, two);
  EXPECT_EQ(std::memcmp(one.data(), two.data(), one.size() * sizeof(SurfaceJet)), 0);
}

// The transpose lists every entry once, under its own vertex, in increasing order; the volume
// gradient gathered over it (subdivision/surface_geometry.hpp) is bitwise the scatter over the
// points in order, on one thread and on two inside a parallel region. Catches an entry lost or
// listed twice, a gather in another order (other bits), a work-shared loop without its barrier.
TEST(SurfaceStencils, TheTransposeGathersTheScattersBits) {
  const mesh::TriMesh m = test_meshes::distort(mesh::geodesic_sphere(mesh::Base::icosahedron, 3), 0.03);
  const SurfaceStencils s(m, Evaluation::modified_loop, Quadrature::three_point);
  const int nv = static_cast<int>(m.vertices.size());
  ASSERT_EQ(s.vertex_count(), nv);
  std::vector<int> seen(s.vertices().size(), 0);
  for (int v = 0; v < nv; ++v)
    for (int i = s.vertex_offsets()[v]; i < s.vertex_offsets()[v + 1]; ++i) {
      const int k = s.vertex_entries()[i];
      EXPECT_EQ(s.vertices()[k], v);
      if (i > s.vertex_offsets()[v]) {
        EXPECT_LT(s.vertex_entries()[i - 1], k);
      }
      ++seen[k];
    }
  for (int n : seen) EXPECT_EQ(n, 1);
  std::vector<SurfaceJet> jets;
  s.evaluate(m.vertices, jets);
  const Vec3 origin{0.01, -0.02, 0.03};
  // The scatter (dV/dx_I = sum_p w [N m + N_1 (a2 x x) + N_2 (x x a1)] / 3), points in order.
  std::vector<Vec3> scatter(static_cast<std::size_t>(nv));
  for (int p = 0; p < s.point_count(); ++p) {
    const Vec3 x = jets[p].x - origin;
    const Vec3 mm = cross(jets[p].a1, jets[p].a2), t1 = cross(jets[p].a2, x), t2 = cross(x, jets[p].a1);
    const double w = s.weight(p) / 3.0;
    for (int k = s.begin(p); k < s.end(p); ++k) {
      const double* N = &s.weights()[6 * static_cast<std::size_t>(k)];
      scatter[s.vertices()[k]] += w * (N[0] * mm + N[1] * t1 + N[2] * t2);
    }
  }
  std::vector<Vec3> serial(static_cast<std::size_t>(nv)), shared(static_cast<std::size_t>(nv), Vec3{9, 9, 9});
  std::vector<Vec3> entries(s.vertices().size()), entries2(s.vertices().size());
  volume_gradient(s, jets, origin, serial, entries);
#pragma omp parallel num_threads(2)
  volume_gradient(s, jets, origin, shared, entries2);
  EXPECT_EQ(std::memcmp(scatter.data(), serial.data(), serial.size() * sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(scatter.data(), shared.data(), shared.size() * sizeof(Vec3)), 0);
}

TEST(SurfaceStencils, CountsSubdividedElements) {
  const mesh::TriMesh m = mesh::geodesic_sphere(mesh::Base::icosahedron, 3);
  EXPECT_EQ(SurfaceStencils(m, Evaluation::loop).subdivided_elements(), 60);
  EXPECT_EQ(SurfaceStencils(m, Evaluation::paper).subdivided_elements(), 60);
  EXPECT_EQ(SurfaceStencils(m, Evaluation::modified_loop).subdivided_elements(), 240);  // + 180 second-ring
}

TEST(SurfaceStencils, ModifiedRulesNeedSeparatedExtraordinaryVertices) {
  const mesh::TriMesh ico = mesh::base_polyhedron(mesh::Base::icosahedron);  // every edge joins two valence-5 vertices
  EXPECT_THROW(SurfaceStencils(ico, Evaluation::modified_loop), ConfigError);
  EXPECT_NO_THROW(SurfaceStencils(ico, Evaluation::loop));
  EXPECT_NO_THROW(SurfaceStencils(separate_extraordinary_vertices(ico), Evaluation::paper));
}
