// The red-cell options of a capsule (sim/capsule.hpp, docs/rbc.md). Catches:
// a wrong rim radius for a length scale; an Evans-Fung limit surface that does
// not converge to the exact area, volume, reduced volume and curvatures (a
// wrong map, a wrong curvature sign); a stress-free state that is not
// force-free when it is the initial shape, or that is not pre-stressed when it
// is a sphere or spheroid; a reference that does not keep the membrane's area;
// a wrong sign of the uniform reference curvature; an inclination that rotates
// about the wrong axis or leaves the reference behind; mapped meshes whose
// triangles degenerate; and conditional keys accepted where they mean nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "capsflow/analysis/taylor_deformation.hpp"
#include "capsflow/config/loader.hpp"
#include "capsflow/core/error.hpp"
#include "capsflow/mesh/quality.hpp"
#include "capsflow/mesh/shapes.hpp"
#include "capsflow/sim/capsule.hpp"
#include "capsflow/subdivision/surface_geometry.hpp"

using namespace capsflow;
using std::numbers::pi;

namespace {

config::CapsuleConfig capsule(const std::vector<std::string>& o) { return config::build(config::builtin_default(o)).capsules[0]; }

std::vector<std::string> cell(std::vector<std::string> extra, int level = 3) {
  std::vector<std::string> o{"capsule[0].shape=biconcave", "capsule[0].law=skalak", "capsule[0].area_dilation=10",
                             "capsule[0].level=" + std::to_string(level)};
  o.insert(o.end(), extra.begin(), extra.end());
  return o;
}

std::vector<subdivision::SurfaceJet> jets_of(const sim::Capsule& cap, const std::vector<Vec3>& x) {
  std::vector<subdivision::SurfaceJet> jets;
  cap.stencils->evaluate(x, jets);
  return jets;
}

double max_force(sim::Capsule& cap) {
  cap.forces->compute(cap.x, cap.F);
  double m = 0;
  for (const auto& f : cap.F) m = std::max(m, norm(f));
  return m;
}

}  // namespace

TEST(RedCell, LengthScales) {
  // volume: V = 4 pi / 3; area: A = 4 pi; rim: R0 = 1 (the control points reach the rim exactly).
  const auto vol = sim::make_capsule(capsule(cell({"capsule[0].length_scale=volume"}, 4)));
  const auto area = sim::make_capsule(capsule(cell({"capsule[0].length_scale=area"}, 4)));
  const auto rim = sim::make_capsule(capsule(cell({"capsule[0].length_scale=rim"}, 4)));
  const auto Iv = subdivision::integrate(*vol.stencils, jets_of(vol, vol.x));
  const auto Ia = subdivision::integrate(*area.stencils, jets_of(area, area.x));
  // The limit surface lies slightly inside the exact one (measured 4.2e-3 low at level 4, second order).
  EXPECT_NEAR(Iv.volume / (4 * pi / 3), 1, 5e-3);
  EXPECT_NEAR(Ia.area / (4 * pi), 1, 5e-3);
  double rmax = 0;
  for (const auto& p : rim.x) rmax = std::max(rmax, std::hypot(p.x, p.z));  // symmetry axis along y
  EXPECT_NEAR(rmax, 1.0, 1e-14);
  EXPECT_NEAR(sim::evans_fung_rim_radius_for(config::LengthScale::area), 1.1969719, 1e-6);
  // Exact: (4 pi / 3 / 1.574049)^(1/3) = 1.385766, 1 / 0.721622 = 1.385766.
  EXPECT_NEAR(std::cbrt(4 * pi / 3 / sim::evans_fung_volume), sim::evans_fung_rim_radius, 2e-6);
}

TEST(RedCell, EvansFungLimitSurfaceConverges) {
  // Exact values for R0 = 1 (docs/rbc.md): A = 8.770855, V = 1.574049, v = 0.644439,
  // H(r -> 0) = -1.898978, H(rim) = 2.192799 with H = +1/R on a sphere (outward
  // normal), i.e. kappa_m = -H in the code's convention.
  const double A = 8.770855, V = 1.574049, v = 0.644439, H0 = -1.898978, Hrim = 2.192799;
  EXPECT_NEAR(mesh::EvansFung::curvatures(1e-6, 1.0).H, H0, 1e-6);
  EXPECT_NEAR(mesh::EvansFung::curvatures(1 - 1e-9, 1.0).H, Hrim, 1e-4);
  std::array<double, 5> prev{};
  for (int level = 2; level <= 5; ++level) {
    const auto cap = sim::make_capsule(capsule(cell({"capsule[0].length_scale=rim"}, level)));
    const auto jets = jets_of(cap, cap.x);
    const auto I = subdivision::integrate(*cap.stencils, jets);
    // Quadrature points nearest the axis (dimple) and farthest out (rim); the
    // curvature there against the exact value at that radius.
    double r_axis = 1e9, H_axis = 0, r_rim = 0, H_rim = 0;
    for (const auto& j : jets) {
      const auto g = subdivision::point_geometry(j);
      const double r = std::hypot(g.x.x, g.x.z);
      if (g.x.y > 0 && r < r_axis) r_axis = r, H_axis = -g.kappa_m;
      if (r > r_rim) r_rim = r, H_rim = -g.kappa_m;
    }
    const std::array<double, 5> err{std::abs(I.area / A - 1), std::abs(I.volume / V - 1), std::abs(I.reduced_volume / v - 1),
                                    std::abs(H_axis / H0 - 1), std::abs(H_rim / Hrim - 1)};
    std::printf("Evans-Fung level %d (%zu elements): rel. errors area %.2e volume %.2e reduced volume %.2e; "
                "H at r = %.4f: %.5f (exact there %.5f), at r = %.5f: %.5f (exact there %.5f)\n",
                level, cap.mesh.faces.size(), err[0], err[1], err[2], r_axis, H_axis,
                mesh::EvansFung::curvatures(r_axis, 1.0).H, r_rim, H_rim,
                r_rim < 1 ? mesh::EvansFung::curvatures(r_rim, 1.0).H : Hrim);
    if (level > 2) {
      for (int k = 0; k < 5; ++k) {
        EXPECT_LT(err[k], prev[k]) << "quantity " << k << " level " << level;
      }
      for (int k = 0; k < 3; ++k) {
        EXPECT_GT(std::log2(prev[k] / err[k]), 1.8) << "second order, quantity " << k << " level " << level;
      }
    }
    prev = err;
  }
  // Measured at level 5: 1.04e-3, 1.04e-3, 5.2e-4 (second order), H 2.7e-3 and 8.1e-4.
  EXPECT_LT(prev[0], 1.5e-3);
  EXPECT_LT(prev[1], 1.5e-3);
  EXPECT_LT(prev[2], 1e-3);
  EXPECT_LT(prev[3], 1e-2);
  EXPECT_LT(prev[4], 1e-2);
}

TEST(RedCell, MeshQualityAfterTheMap) {
  // The Evans-Fung map squeezes the polar triangles along the axis; the
  // aspect ratio R / (2r) stays bounded as the mesh is refined (it does not
  // grow with the level) and the smallest angle stays well away from 0.
  for (int level = 2; level <= 5; ++level) {
    // With a sphere reference, cap.reference is the geodesic sphere before the map.
    const auto cap = sim::make_capsule(capsule(cell({"capsule[0].reference_shape=sphere"}, level)));
    const auto q = mesh::mesh_quality(cap.mesh.faces, cap.x);
    const auto s = mesh::mesh_quality(cap.mesh.faces, cap.reference);
    std::printf("biconcave level %d: min angle %.2f deg, max angle %.2f deg, max aspect %.3f, mean aspect %.3f "
                "(sphere before the map: %.2f deg, max aspect %.3f)\n",
                level, q.min_angle * 180 / pi, q.max_angle * 180 / pi, q.max_aspect_ratio, q.mean_aspect_ratio,
                s.min_angle * 180 / pi, s.max_aspect_ratio);
    EXPECT_GT(q.min_angle, 20 * pi / 180);
    EXPECT_LT(q.max_aspect_ratio, 2.0);
    EXPECT_GT(q.max_aspect_ratio, s.max_aspect_ratio) << "the map distorts the sphere's triangles";
  }
  EXPECT_NEAR(mesh::aspect_ratio({0, 0, 0}, {1, 0, 0}, {0.5, std::sqrt(3) / 2, 0}), 1.0, 1e-14);
  EXPECT_NEAR(mesh::aspect_ratio({0, 0, 0}, {1, 0, 0}, {0, 1, 0}), (1 + std::sqrt(2)) / 2, 1e-14);
}

TEST(RedCell, InitialReferenceIsForceFreeOtherReferencesArePrestressed) {
  auto initial = sim::make_capsule(capsule(cell({})));
  auto sphere = sim::make_capsule(capsule(cell({"capsule[0].reference_shape=sphere"})));
  auto oblate = sim::make_capsule(capsule(cell({"capsule[0].reference_shape=oblate", "capsule[0].reference_aspect=0.7"})));
  const double f_initial = max_force(initial), f_sphere = max_force(sphere), f_oblate = max_force(oblate);
  const double e_sphere = sphere.forces->last_in_plane_energy(), e_oblate = oblate.forces->last_in_plane_energy();
  std::printf("max |F| at t = 0: initial %.3e, sphere %.3e, oblate(0.7) %.3e; in-plane energy sphere %.4e, oblate %.4e\n",
              f_initial, f_sphere, f_oblate, e_sphere, e_oblate);
  EXPECT_LT(f_initial, 1e-12 * f_sphere + 1e-13);
  EXPECT_NEAR(initial.forces->last_in_plane_energy(), 0.0, 1e-12);
  EXPECT_GT(f_sphere, 0.1);
  EXPECT_GT(e_sphere, 0.0);
  EXPECT_GT(f_oblate, 0.0);
  EXPECT_LT(e_oblate, e_sphere) << "the oblate spheroid is closer to the cell than the sphere";
  // The reference keeps the membrane's area exactly (no net dilation), and
  // keeps the vertex numbering (the sphere's points are the map's preimages).
  for (const auto* cap : {&sphere, &oblate}) {
    const auto I0 = subdivision::integrate(*cap->stencils, jets_of(*cap, cap->x));
    const auto Ir = subdivision::integrate(*cap->stencils, jets_of(*cap, cap->reference));
    EXPECT_NEAR(Ir.area / I0.area, 1.0, 1e-13);
  }
  const auto Is = subdivision::integrate(*sphere.stencils, jets_of(sphere, sphere.reference));
  EXPECT_NEAR(Is.reduced_volume, 1.0, 2e-3);
  for (const auto* cap : {&sphere, &oblate})
    for (std::size_t i = 0; i < cap->x.size(); ++i) {
      // A cell point and its reference point lie on the same side of the disc plane (y = 0) and at the same azimuth.
      const Vec3 p = cap->x[i], q = cap->reference[i];
      EXPECT_GE(p.y * q.y, -1e-12) << i;
      const double rp = std::hypot(p.x, p.z), rq = std::hypot(q.x, q.z);
      if (rp < 1e-9) continue;  // on the axis
      EXPECT_NEAR((p.x * q.z - p.z * q.x) / (rp * rq), 0.0, 1e-9) << i;
      EXPECT_GT(p.x * q.x + p.z * q.z, 0.0) << i;
    }
}

TEST(RedCell, BendingReference) {
  // From the stress-free sphere: the biconcave cell starts with a bending moment;
  // from the initial shape: none.
  auto own = sim::make_capsule(capsule(cell({"capsule[0].reference_shape=sphere"})));
  auto from_sphere = sim::make_capsule(capsule(cell({"capsule[0].reference_shape=sphere", "capsule[0].bending_reference=stress_free"})));
  max_force(own);
  max_force(from_sphere);
  EXPECT_NEAR(own.forces->last_bending_energy(), 0.0, 1e-20);
  EXPECT_GT(from_sphere.forces->last_bending_energy(), 0.0);
  // Uniform kappa_m^R: -1 is the unit sphere's own curvature (kappa_m = -1/R), +1 the wrong sign.
  auto right = sim::make_capsule(capsule({"capsule[0].bending_reference=uniform", "capsule[0].reference_mean_curvature=-1.0"}));
  auto wrong = sim::make_capsule(capsule({"capsule[0].bending_reference=uniform", "capsule[0].reference_mean_curvature=1.0"}));
  max_force(right);
  max_force(wrong);
  const double kappa_B = sim::membrane_model(capsule({})).bending.kappa_B;
  // (kappa_m - c)^2 = 4 on the whole sphere for c = +1: E = 2 kappa_B 4 (4 pi).
  EXPECT_NEAR(wrong.forces->last_bending_energy() / (32 * pi * kappa_B), 1, 1e-2);
  EXPECT_LT(right.forces->last_bending_energy(), 1e-4 * wrong.forces->last_bending_energy());
}

TEST(RedCell, InclinationRotatesShapeAndReferenceAboutZ) {
  const auto theta = [](const std::vector<std::string>& o) {
    const auto cap = sim::make_capsule(capsule(o));
    return analysis::capsule_shape(*cap.stencils, jets_of(cap, cap.x)).theta;
  };
  const std::vector<std::string> ell{"capsule[0].shape=ellipsoid", "capsule[0].axes=[1.4, 0.8, 0.9]", "capsule[0].level=3"};
  const double base = theta(ell);
  EXPECT_NEAR(base, 0.0, 1e-12);
  for (double t0 : {0.3, -0.7, 2.0}) {
    auto o = ell;
    o.push_back("capsule[0].inclination=" + std::to_string(t0));
    const double expected = std::remainder(t0, pi);  // theta is defined mod pi, in (-pi/2, pi/2]
    EXPECT_NEAR(theta(o), expected, 1e-9) << t0;
  }
  // The biconcave cell: disc in the x-z plane, so theta = 0, then theta = theta0.
  EXPECT_NEAR(theta(cell({})), 0.0, 1e-12);
  EXPECT_NEAR(theta(cell({"capsule[0].inclination=0.5"})), 0.5, 1e-9);
  // The reference turns with the cell: the pre-stress does not depend on theta0.
  auto flat = sim::make_capsule(capsule(cell({"capsule[0].reference_shape=oblate"})));
  auto tilted = sim::make_capsule(capsule(cell({"capsule[0].reference_shape=oblate", "capsule[0].inclination=0.9",
                                                "capsule[0].center=[0.5, 0.2, -0.3]"})));
  max_force(flat);
  max_force(tilted);
  EXPECT_NEAR(tilted.forces->last_in_plane_energy() / flat.forces->last_in_plane_energy(), 1.0, 1e-12);
}

TEST(RedCell, OrientationIsARotationVectorBeforeTheInclination) {
  // [0, 0, t] equals inclination t; a quarter turn about x puts the cell's axis along z (the disc
  // in the shear plane, theta then that of a disc diameter in x-y: 0); about z after x.
  const auto points = [](const std::vector<std::string>& o) { return sim::make_capsule(capsule(o)).x; };
  const auto a = points(cell({"capsule[0].inclination=0.4"})), b = points(cell({"capsule[0].orientation=[0.0, 0.0, 1.0, 0.4]"}));
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_LT(norm(a[i] - b[i]), 1e-13);
  const auto flat = points(cell({"capsule[0].orientation=[1.0, 0.0, 0.0, 1.5707963267948966]", "capsule[0].length_scale=rim"}));
  double zmax = 0, ymax = 0;
  for (const auto& p : flat) zmax = std::max(zmax, std::abs(p.z)), ymax = std::max(ymax, std::abs(p.y));
  EXPECT_LT(zmax, 0.34) << "thin along z: half-thickness at most 0.328 R0";
  EXPECT_NEAR(ymax, 1.0, 1e-12);
  // Composition order: x quarter turn, then z: the axis (z after the first turn) stays along z.
  const auto both = points(cell({"capsule[0].orientation=[1.0, 0.0, 0.0, 1.5707963267948966]", "capsule[0].inclination=0.7",
                                 "capsule[0].length_scale=rim"}));
  double zmax2 = 0;
  for (const auto& p : both) zmax2 = std::max(zmax2, std::abs(p.z));
  EXPECT_NEAR(zmax2, zmax, 1e-12);
  // The wall check knows the rotated ellipsoid: semi-axis 3 along y after a quarter turn about z.
  EXPECT_THROW(capsule({"domain.size=[10.0, 5.0, 10.0]", "capsule[0].shape=ellipsoid", "capsule[0].axes=[3.0, 1.0, 1.0]",
                        "capsule[0].orientation=[0.0, 0.0, 1.0, 1.5707963267948966]"}),
               ConfigError);
  EXPECT_NO_THROW(capsule({"domain.size=[10.0, 5.0, 10.0]", "capsule[0].shape=ellipsoid", "capsule[0].axes=[3.0, 1.0, 1.0]"}));
}

TEST(RedCell, ConditionalKeys) {
  // Each key is refused where it means nothing, and a uniform bending reference needs its value.
  EXPECT_THROW(capsule({"capsule[0].length_scale=area"}), ConfigError);  // sphere
  EXPECT_THROW(capsule({"capsule[0].reference_aspect=0.5"}), ConfigError);  // reference_shape initial
  EXPECT_THROW(capsule({"capsule[0].reference_mean_curvature=-1.0"}), ConfigError);
  EXPECT_THROW(capsule({"capsule[0].bending_reference=uniform"}), ConfigError);
  EXPECT_THROW(capsule({"capsule[0].reference_shape=oblate", "capsule[0].reference_aspect=1.5"}), ConfigError);
  EXPECT_THROW(capsule({"capsule[0].reference_shape=cube"}), ConfigError);
  EXPECT_EQ(*capsule({"capsule[0].reference_shape=oblate"}).reference_aspect, 0.7);
  EXPECT_EQ(capsule(cell({})).length_scale, config::LengthScale::volume);
}

TEST(RedCell, ExamplesLoad) {
  // examples/rbc_swinging.toml and rbc_tumbling.toml stay valid and keep their regimes' parameters.
  const auto sw = config::build(config::load_file(std::string(CAPSFLOW_SOURCE_DIR) + "/examples/rbc_swinging.toml"));
  const auto tu = config::build(config::load_file(std::string(CAPSFLOW_SOURCE_DIR) + "/examples/rbc_tumbling.toml"));
  for (const auto* cfg : {&sw, &tu}) {
    ASSERT_EQ(cfg->capsules.size(), 1u);
    EXPECT_EQ(cfg->capsules[0].shape, config::Shape::biconcave);
    EXPECT_EQ(cfg->capsules[0].law, config::Law::skalak);
    EXPECT_EQ(cfg->capsules[0].bending, 0.01);
  }
  EXPECT_GT(sw.capsules[0].G, tu.capsules[0].G);
  EXPECT_LT(sw.capsules[0].viscosity_ratio, tu.capsules[0].viscosity_ratio);
}
