// Catches: wrong shape maps (axes swapped, the Evans-Fung profile scaled or
// centred wrongly) and a broken mesh after the map.
#include "capsflow/mesh/shapes.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "capsflow/mesh/geodesic.hpp"

using namespace capsflow;
using namespace capsflow::mesh;

TEST(Shapes, EllipsoidVerticesOnTheEllipsoid) {
  const TriMesh m = ellipsoid(geodesic_sphere(Base::icosahedron, 3), {2.0, 1.0, 0.5});
  for (const auto& p : m.vertices) EXPECT_NEAR(p.x * p.x / 4 + p.y * p.y + p.z * p.z / 0.25, 1.0, 1e-13);
}

TEST(Shapes, EvansFungProfile) {
  const double R0 = 1.3;
  const TriMesh m = evans_fung(geodesic_sphere(Base::icosahedron, 4), R0);
  double zmax = 0;
  for (const auto& p : m.vertices) {
    const double r = std::hypot(p.x, p.y);
    EXPECT_LE(r, R0 * (1 + 1e-14));
    // The preimage (x, y, z) / profile lies on the unit sphere (exact even at
    // the rim, where z(r) has an infinite slope).
    const double rho2 = r * r / (R0 * R0);
    const double zeta = p.z / (0.5 * R0 * (EvansFung::C0 + EvansFung::C2 * rho2 + EvansFung::C4 * rho2 * rho2));
    EXPECT_NEAR(rho2 + zeta * zeta, 1.0, 1e-13);
    EXPECT_NEAR(std::abs(p.z), EvansFung::half_thickness(r, R0), 1e-6);
    zmax = std::max(zmax, std::abs(p.z));
  }
  // Centre thickness C0 R0 (validation notes 2): half of it at r = 0.
  EXPECT_NEAR(EvansFung::half_thickness(0, R0), 0.5 * 0.207161 * R0, 1e-15);
  EXPECT_NEAR(EvansFung::half_thickness(0.6 * R0, R0) / R0, 0.313029, 1e-6);
  EXPECT_NEAR(zmax / R0, 0.3282, 2e-3);  // the profile peaks near r = 0.7 R0
  EXPECT_NO_THROW(Topology(m.faces, static_cast<int>(m.vertices.size())));
}

TEST(Shapes, EvansFungCurvaturesMatchTheReferenceTable) {
  // validation notes 2 (R0 = 1): r, H, K.
  const double table[][3] = {{0.05, -1.860973, 3.462864}, {0.2, -1.403596, 1.917197}, {0.4, -0.535153, -0.040058},
                             {0.6, 0.747717, -0.873031}, {0.8, 2.199579, 1.876641}, {0.95, 1.736133, 2.322676}};
  for (const auto& row : table) {
    const auto c = EvansFung::curvatures(row[0], 1.0);
    EXPECT_NEAR(c.H, row[1], 2e-6) << row[0];
    EXPECT_NEAR(c.K, row[2], 2e-6) << row[0];
  }
  const auto scaled = EvansFung::curvatures(0.8 * 2.0, 2.0);
  EXPECT_NEAR(scaled.H, 2.199579 / 2.0, 1e-6);
}
