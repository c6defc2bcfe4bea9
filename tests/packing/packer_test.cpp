// The random packing. Catches: overlapping or wall-crossing placements
// (checked independently of the packer: red cells by samples of the exact
// cell surface, spheres and ellipsoids by the exact distance from samples of
// one surface to the other ellipsoid and by their exact extent in y), a
// volume fraction other than asked (against the cell volume integrated here),
// results that depend on anything but the seed, and an impossible target that
// hangs or returns a bad packing instead of saying how far it got.
// Mutations tried by hand in src/capsflow/packing/packer.cpp, which the
// packer's own check_packing cannot see (it shares the packer's geometry):
// pairs grown by 0 instead of min_gap / 2 (least gaps 0.002 and 0.003),
// pairs tested without the periodic wrap of the centre offset (overlaps), and
// 0.9 wall_gap at the walls (0.27): each fails
// SpheresAndEllipsoidsKeepTheGapsByExactDistance (the last two also
// ExactCellsKeepTheGapsOnASurfaceSample).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "capsflow/core/error.hpp"
#include "capsflow/mesh/shapes.hpp"
#include "capsflow/packing/packer.hpp"

using namespace capsflow;
using namespace capsflow::packing;

namespace {

PackingRequest rbc_request(int count, Vec3 box, std::uint64_t seed = 1) {
  PackingRequest r;
  r.shape = evans_fung_shape(mesh::evans_fung_unit_volume_rim_radius);
  r.count = count;
  r.box = box;
  r.seed = seed;
  return r;
}

// Inside the exact Evans-Fung cell centred at c with rotation R?
bool inside_cell(const Vec3& p, const Placement& cell) {
  const double R0 = mesh::evans_fung_unit_volume_rim_radius;
  const Vec3 q = rotation_matrix(orientation_of(cell)).transposed() * (p - cell.center);
  const double r = std::hypot(q.x, q.y);
  return r < R0 && std::abs(q.z) < mesh::EvansFung::half_thickness(r, R0);
}

// Distance from q (body frame) to the ellipsoid with semi-axes e, or -1 inside: the closest point is
// e_i^2 q_i / (t + e_i^2) with t > 0 the root of sum (e_i q_i / (t + e_i^2))^2 = 1 (decreasing in t),
// found by bisection to round-off.
double distance_to_ellipsoid(const Vec3& q, const Vec3& e) {
  auto f = [&](double t) {
    double sum = 0;
    for (int i = 0; i < 3; ++i) {
      const double c = e[i] * q[i] / (t + e[i] * e[i]);
      sum += c * c;
    }
    return sum - 1;
  };
  if (f(0) <= 0) return -1;
  double lo = 0, hi = norm(q) * std::max({e.x, e.y, e.z});  // f(hi) < 0
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) (f(0.5 * (lo + hi)) > 0 ? lo : hi) = 0.5 * (lo + hi);
  Vec3 x;
  for (int i = 0; i < 3; ++i) x[i] = e[i] * e[i] * q[i] / (lo + e[i] * e[i]);
  return norm(q - x);
}

// For ellipsoids (spheres among them): every sample of each surface (polar x azimuth grid) at least
// min_gap from every other ellipsoid's nearest periodic image by exact point-to-ellipsoid distance,
// so a pair closer than min_gap shows up to the sampling (3 degrees; it can only overestimate the
// distance), and each body's exact extent in y, sqrt(sum_k (R_yk e_k)^2), at least wall_gap from the
// walls.
void expect_apart_by_exact_distance(const PackingRequest& req, const std::vector<Placement>& placements) {
  ASSERT_EQ(req.shape.kind, Shape::Kind::ellipsoid);
  ASSERT_EQ(placements.size(), static_cast<std::size_t>(req.count));
  const Vec3 e = req.shape.axes;
  const double reach = 2 * std::max({e.x, e.y, e.z}) + 0.5;  // pairs farther apart are > 0.5 apart
  double nearest = 1e300, wall = 1e300;
  long inside = 0;  // surface samples inside another body
  for (std::size_t a = 0; a < placements.size(); ++a) {
    const Mat3 Qa = rotation_matrix(orientation_of(placements[a]));
    const double extent =
        std::sqrt(std::pow(Qa.m[1][0] * e.x, 2) + std::pow(Qa.m[1][1] * e.y, 2) + std::pow(Qa.m[1][2] * e.z, 2));
    wall = std::min(wall, 0.5 * req.box.y - std::abs(placements[a].center.y) - extent);
    for (std::size_t b = 0; b < placements.size(); ++b) {
      if (b == a) continue;
      Vec3 d = placements[b].center - placements[a].center;  // nearest image of b
      d.x -= req.box.x * std::round(d.x / req.box.x);
      d.z -= req.box.z * std::round(d.z / req.box.z);
      if (norm(d) > reach) continue;
      const Mat3 QbT = rotation_matrix(orientation_of(placements[b])).transposed();
      for (int i = 0; i <= 60; ++i)
        for (int j = 0; j < 120; ++j) {
          const double t = std::numbers::pi * i / 60, phi = 2 * std::numbers::pi * j / 120;
          const Vec3 body{e.x * std::sin(t) * std::cos(phi), e.y * std::sin(t) * std::sin(phi), e.z * std::cos(t)};
          const double dist = distance_to_ellipsoid(QbT * (Qa * body - d), e);
          if (dist < 0 && inside++ == 0) ADD_FAILURE() << "a surface point of body " << a << " inside body " << b;
          nearest = std::min(nearest, dist);
        }
    }
  }
  std::printf("%d bodies: least surface distance %.4f (min_gap %.2f), least wall distance %.4f (wall_gap %.2f), "
              "%ld samples inside another body\n",
              req.count, nearest, req.min_gap, wall, req.wall_gap, inside);
  EXPECT_EQ(inside, 0);
  EXPECT_GE(nearest, req.min_gap);
  EXPECT_GE(wall, req.wall_gap - 1e-12);
}

}  // namespace

TEST(Packer, ThirtyPercentOfRedCellsInAThinBoxWithoutOverlap) {
  // 18 cells in 8 x 4 x 8: 29.5 %, the paper's density in a quarter of its box.
  const auto req = rbc_request(18, {8, 4, 8});
  const PackingResult res = pack(req);
  ASSERT_EQ(res.placements.size(), 18u);
  // The cell volume 2 pi int_0^R0 2 h(r) r dr (midpoint rule in r = R0 sin t, fine enough for 1e-6),
  // not the packer's shape volume.
  const double R0 = mesh::evans_fung_unit_volume_rim_radius;
  double cell = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double t = (k + 0.5) * 0.5 * std::numbers::pi / n, r = R0 * std::sin(t);
    cell += 4 * std::numbers::pi * mesh::EvansFung::half_thickness(r, R0) * r * R0 * std::cos(t) * 0.5 * std::numbers::pi / n;
  }
  EXPECT_NEAR(res.volume_fraction, 18 * cell / (8 * 4 * 8), 1e-5);
  EXPECT_EQ(check_packing(req, res.placements), "");
  for (const auto& p : res.placements) {
    EXPECT_GE(p.center.x, -4.0);
    EXPECT_LT(p.center.x, 4.0);
    EXPECT_GE(p.center.z, -4.0);
    EXPECT_LT(p.center.z, 4.0);
  }
}

TEST(Packer, ExactCellsKeepTheGapsOnASurfaceSample) {
  // Sample each exact cell's surface (meridian x azimuth grid, both faces) and
  // check: no sample inside another cell, samples at least min_gap apart
  // across cells (nearest periodic image), at least wall_gap from the walls.
  const auto req = rbc_request(8, {8, 4, 8}, 5);
  const auto res = pack(req);
  const double R0 = mesh::evans_fung_unit_volume_rim_radius;
  std::vector<std::vector<Vec3>> surf(res.placements.size());
  for (std::size_t c = 0; c < res.placements.size(); ++c) {
    const Mat3 Q = rotation_matrix(orientation_of(res.placements[c]));
    for (int i = 0; i <= 24; ++i)
      for (int j = 0; j < 48; ++j)
        for (double side : {-1.0, 1.0}) {
          const double r = R0 * std::sin(0.5 * 3.141592653589793 * i / 24), phi = 2 * 3.141592653589793 * j / 48;
          const Vec3 body{r * std::cos(phi), r * std::sin(phi), side * mesh::EvansFung::half_thickness(r, R0)};
          surf[c].push_back(res.placements[c].center + Q * body);
        }
  }
  double nearest = 1e300, wall = 1e300;
  for (std::size_t a = 0; a < surf.size(); ++a) {
    for (const Vec3& p : surf[a]) {
      wall = std::min(wall, 2.0 - std::abs(p.y));
      for (std::size_t b = 0; b < surf.size(); ++b) {
        if (b == a) continue;
        Placement img = res.placements[b];  // the image of b nearest to p
        img.center.x += 8 * std::round((p.x - img.center.x) / 8);
        img.center.z += 8 * std::round((p.z - img.center.z) / 8);
        EXPECT_FALSE(inside_cell(p, img)) << "sample of cell " << a << " inside cell " << b;
        if (b > a)
          for (const Vec3& q0 : surf[b]) {
            Vec3 q = q0 + (img.center - res.placements[b].center);
            nearest = std::min(nearest, norm(p - q));
          }
      }
    }
  }
  EXPECT_GE(nearest, req.min_gap);
  EXPECT_GE(wall, req.wall_gap);
}

TEST(Packer, TheSeedAloneDecidesThePacking) {
  const auto a = pack(rbc_request(6, {8, 4, 8}, 11)), b = pack(rbc_request(6, {8, 4, 8}, 11));
  const auto c = pack(rbc_request(6, {8, 4, 8}, 12));
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(a.placements[i].center, b.placements[i].center);
    EXPECT_EQ(a.placements[i].rotation.w, b.placements[i].rotation.w);
  }
  EXPECT_NE(a.placements[0].center, c.placements[0].center);
}

TEST(Packer, SpheresAndEllipsoidsKeepTheGapsByExactDistance) {
  PackingRequest s;
  s.shape = sphere_shape();
  s.count = 20;
  s.box = {8, 4, 8};  // 32.7 %
  expect_apart_by_exact_distance(s, pack(s).placements);
  PackingRequest e = s;
  e.shape = ellipsoid_shape({1.4, 0.9, 0.8});
  e.count = 12;
  expect_apart_by_exact_distance(e, pack(e).placements);
}

TEST(Packer, AnImpossibleTargetIsRefusedSayingWhatWasReached) {
  // 60 % of red cells: beyond what the bounding bodies can reach; refused at
  // once (no sweeps), saying how many could fit.
  const auto req = rbc_request(21, {6, 4, 6});
  try {
    pack(req);
    FAIL() << "60 % was packed";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("21 capsules cannot be packed"), std::string::npos) << m;
    EXPECT_NE(m.find("at most 12 capsules"), std::string::npos) << m;
  }
  // Possible but not within the sweeps allowed: the message says how far it got.
  auto slow = rbc_request(74, {16, 4, 16});
  slow.max_sweeps = 20;
  try {
    pack(slow);
    FAIL() << "30 % packed in 20 sweeps";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("reached scale"), std::string::npos) << e.what();
  }
  // A box too thin for the cell at any orientation, and one shorter than a cell.
  EXPECT_THROW(pack(rbc_request(1, {8, 1.4, 8})), ConfigError);
  EXPECT_THROW(pack(rbc_request(1, {2.5, 4, 8})), ConfigError);
}
