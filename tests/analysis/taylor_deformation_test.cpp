// Catches: wrong second moments (D of a known ellipsoid), a wrong angle
// convention (theta of a rotated ellipsoid), a centroid that moves the
// moments, and a volume off the limit surface's by more than 5e-4 (mutation
// tried by hand: the volume quadrature's 1/3 as 1/2.95 in
// subdivision/surface_geometry.cpp, +1.7 %, passed the sphere's former 1.4 %
// tolerance around the unit sphere and fails SphereHasNoDeformation; the
// ellipsoid's L and B, which divide by the volume, see it too).
#include "capsflow/analysis/taylor_deformation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "capsflow/mesh/geodesic.hpp"
#include "capsflow/mesh/shapes.hpp"
#include "capsflow/subdivision/refine.hpp"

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
  const mesh::TriMesh m = mesh::geodesic_sphere(mesh::Base::octahedron, 4);
  const auto s = shape_of(m);
  EXPECT_LT(s.D, 1e-12);
  EXPECT_NEAR(s.L, 1.0, 5e-3);
  // The volume against the limit surface's own, found without the quadrature: Loop refinement
  // (modified rules) keeps the limit surface, and the volume of the refined control polyhedron
  // converges to it at 4x per step (measured 4.14561, 4.14104, 4.13990 after 1, 2, 3 steps),
  // so Richardson's extrapolation of steps 1 and 2 gives it to about 2e-6 (4.139519; 4.139520
  // from steps 2 and 3). The limit surface is 1.2 % smaller than the unit sphere (control points
  // on the sphere); the one-point quadrature is 1.2e-4 above it, 5e-4 allowed.
  mesh::TriMesh f = m;
  double polyhedron[2];
  for (double& v : polyhedron) {
    f = subdivision::loop_refine(f, subdivision::Rules::modified);
    v = 0;
    for (const auto& t : f.faces) v += dot(f.vertices[t[0]], cross(f.vertices[t[1]], f.vertices[t[2]])) / 6;
  }
  const double limit = polyhedron[1] - (polyhedron[0] - polyhedron[1]) / 3;
  std::printf("sphere, 2048 elements: volume %.6f, limit surface %.6f (relative %.2e)\n", s.volume, limit, s.volume / limit - 1);
  EXPECT_NEAR(s.volume / limit, 1.0, 5e-4);
}
