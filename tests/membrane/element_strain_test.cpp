// Catches: element stretches from the wrong metric (reference and current
// swapped give 1/lambda), an area dilation that is not lambda1 lambda2, and
// tensions not those of the law at the stretches.
#include "capsflow/membrane/element_strain.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "capsflow/membrane/tensions.hpp"
#include "capsflow/mesh/geodesic.hpp"

using namespace capsflow;

TEST(ElementStrain, UniformInflationAndUniaxialStretch) {
  const mesh::TriMesh m = mesh::geodesic_sphere(mesh::Base::icosahedron, 2);
  const subdivision::SurfaceStencils s(m, subdivision::Evaluation::modified_loop, subdivision::Quadrature::three_point);
  std::vector<subdivision::SurfaceJet> ref, cur;
  s.evaluate(m.vertices, ref);
  // Inflation by 1.2: lambda1 = lambda2 = 1.2 everywhere, J = 1.44.
  std::vector<Vec3> inflated = m.vertices;
  for (auto& p : inflated) p = 1.2 * p;
  s.evaluate(inflated, cur);
  const membrane::InPlaneLaw law = membrane::Skalak{1.0, 10.0};
  const auto e = membrane::element_strains(s, ref, cur, &law);
  ASSERT_EQ(e.lambda1.size(), m.faces.size());
  const auto t = membrane::principal_tensions(law, 1.2, 1.2);
  for (std::size_t k = 0; k < m.faces.size(); ++k) {
    EXPECT_NEAR(e.lambda1[k], 1.2, 1e-9);
    EXPECT_NEAR(e.lambda2[k], 1.2, 1e-9);
    EXPECT_NEAR(e.area_dilation[k], 1.44, 1e-9);
    EXPECT_NEAR(e.T1[k], t.T1, 1e-8);
    EXPECT_NEAR(e.T2[k], t.T2, 1e-8);
  }
  // Stretch along x by 1.5: every element has lambda1 in [1, 1.5], lambda2 in [1, 1.5] too
  // (no direction is shortened), and J = lambda1 lambda2; without a law no tensions.
  std::vector<Vec3> stretched = m.vertices;
  for (auto& p : stretched) p.x *= 1.5;
  s.evaluate(stretched, cur);
  const auto u = membrane::element_strains(s, ref, cur, nullptr);
  EXPECT_TRUE(u.T1.empty());
  double largest = 0;
  for (std::size_t k = 0; k < m.faces.size(); ++k) {
    EXPECT_GE(u.lambda1[k], u.lambda2[k]);
    EXPECT_GT(u.lambda2[k], 1 - 1e-9);
    EXPECT_LT(u.lambda1[k], 1.5 + 1e-6);
    largest = std::max(largest, u.lambda1[k]);
  }
  EXPECT_GT(largest, 1.45);  // elements whose tangent plane holds the x axis (near x = 0) are stretched by almost 1.5
}
