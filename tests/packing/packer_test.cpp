// The random packing. Catches: overlapping or wall-crossing placements
// (checked independently of the packer, also by exact cell geometry), a
// volume fraction other than asked, results that depend on anything but the
// seed, and an impossible target that hangs or returns a bad packing
// instead of saying how far it got.
#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace

TEST(Packer, ThirtyPercentOfRedCellsInAThinBoxWithoutOverlap) {
  // 18 cells in 8 x 4 x 8: 29.5 %, the paper's density in a quarter of its box.
  const auto req = rbc_request(18, {8, 4, 8});
  const PackingResult res = pack(req);
  ASSERT_EQ(res.placements.size(), 18u);
  EXPECT_NEAR(res.volume_fraction, 18 * 4.18879 / 256.0, 1e-4);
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

TEST(Packer, SpheresAndEllipsoidsToo) {
  PackingRequest s;
  s.shape = sphere_shape();
  s.count = 20;
  s.box = {8, 4, 8};  // 32.7 %
  EXPECT_EQ(check_packing(s, pack(s).placements), "");
  PackingRequest e = s;
  e.shape = ellipsoid_shape({1.4, 0.9, 0.8});
  e.count = 12;
  EXPECT_EQ(check_packing(e, pack(e).placements), "");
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
