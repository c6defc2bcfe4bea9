// Catches: wrong second moments (D of a known ellipsoid), a wrong angle
// convention (theta of a rotated ellipsoid), and a centroid that moves the
// moments.
#include "capsflow/analysis/taylor_deformation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "capsflow/mesh/geodesic.hpp"
#include "capsflow/mesh/shapes.hpp"

using namespace capsflow;

namespace {
analysis::CapsuleShape shape_of(const mesh::TriMesh& m) {
  const subdivision::SurfaceStencils s(m, subdivision::Evaluation::modified_loop);
  std::vector<subdivision::SurfaceJet> jets;
  s.evaluate(m.vertices, jets);
  return analysis::capsule_shape(s, jets);
}
}  // namespace

TEST(TaylorDeformation, EllipsoidTiltedInTheShearPlane) {
  const double a = 1.3, b = 0.8, tilt = 0.4;
  mesh::TriMesh m = mesh::ellipsoid(mesh::geodesic_sphere(mesh::Base::icosahedron, 5), {a, b, 0.9});
  const Vec3 shift{2.0, -1.0, 0.5};
  for (auto& p : m.vertices) p = Vec3{std::cos(tilt) * p.x - std::sin(tilt) * p.y, std::sin(tilt) * p.x + std::cos(tilt) * p.y, p.z} + shift;
  const auto s = shape_of(m);
  // The limit surface of control points on the ellipsoid is slightly inside it: D to ~1e-3.
  EXPECT_NEAR(s.D, (a - b) / (a + b), 2e-3);
  EXPECT_NEAR(s.theta, tilt, 1e-6);
  EXPECT_LT(norm(s.centroid - shift), 1e-10);
  EXPECT_NEAR(s.L, a, 3e-3);
  EXPECT_NEAR(s.B, b, 3e-3);
}

TEST(TaylorDeformation, SphereHasNoDeformation) {
  const auto s = shape_of(mesh::geodesic_sphere(mesh::Base::octahedron, 4));
  EXPECT_LT(s.D, 1e-12);
  EXPECT_NEAR(s.L, 1.0, 5e-3);
  EXPECT_NEAR(s.volume, 4.0 / 3.0 * std::numbers::pi, 0.06);
}
