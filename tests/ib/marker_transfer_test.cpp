// The three-field transfer of a whole step (ib/marker_transfer.hpp) against the per-field
// ib::spread / ib::interpolate it replaces in the step. Catches: a weight taken from another
// lattice's axis (the three face lattices of a MAC grid differ by half a cell along one axis
// each: component d's own axis must be the face one), markers of one capsule attributed to
// another (offsets), force component d spread onto field d' or a velocity component written into
// another, sums in another order (no longer bitwise), results that depend on the thread count, and
// a marker reaching through a wall that is not refused with the message ib::spread gives.
// Mutation tried by hand: every lattice using lattice 0's axis stencils (weights()) fails the
// first two tests.
#include "capsflow/ib/marker_transfer.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>

#include "capsflow/core/error.hpp"
#include "capsflow/ib/transfer.hpp"

using namespace capsflow;
using namespace capsflow::ib;

namespace {

// The three face lattices of a MAC grid nx x ny x nz on [-Lx/2, Lx/2) x [-Ly/2, Ly/2] x [-Lz/2, Lz/2),
// periodic in x and z, walls in y (v without its bottom wall level).
std::array<Lattice, 3> face_lattices(int nx, int ny, int nz, double Lx, double Ly, double Lz) {
  const double hx = Lx / nx, hy = Ly / ny, hz = Lz / nz;
  const Axis xf{nx, -Lx / 2, hx, true}, xc{nx, -Lx / 2 + hx / 2, hx, true};
  const Axis yf{ny - 1, -Ly / 2 + hy, hy, false}, yc{ny, -Ly / 2 + hy / 2, hy, false};
  const Axis zf{nz, -Lz / 2, hz, true}, zc{nz, -Lz / 2 + hz / 2, hz, true};
  return {Lattice{xf, yc, zc}, Lattice{xc, yf, zc}, Lattice{xc, yc, zf}};
}

struct Markers {
  std::vector<std::vector<Vec3>> x, F;
};

// Three capsules of 40, 7 and 25 markers with |y| < Ly/4 (clear of the walls' kernel layers), some on the periodic seams.
Markers markers(double Lx, double Ly, double Lz) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  Markers m;
  for (int n : {40, 7, 25}) {
    m.x.emplace_back();
    m.F.emplace_back();
    for (int i = 0; i < n; ++i) {
      m.x.back().push_back({Lx * u(rng), 0.5 * Ly * u(rng), Lz * u(rng)});
      m.F.back().push_back({u(rng), u(rng), u(rng)});
    }
  }
  m.x[0][0].x = Lx / 2 - 1e-9;  // on the seams
  m.x[1][0].z = -Lz / 2;
  return m;
}

std::vector<const std::vector<Vec3>*> pointers(const std::vector<std::vector<Vec3>>& v) {
  std::vector<const std::vector<Vec3>*> p;
  for (const auto& e : v) p.push_back(&e);
  return p;
}

const std::vector<std::string> names{"capsule 0 control point", "capsule 1 control point", "capsule 2 control point"};

struct Fields {
  std::array<std::vector<double>, 3> f;
  explicit Fields(const std::array<Lattice, 3>& L) {
    for (int d = 0; d < 3; ++d) f[d].assign(static_cast<std::size_t>(L[d].size()), 0.0);
  }
  std::array<double*, 3> data() { return {f[0].data(), f[1].data(), f[2].data()}; }
};

}  // namespace

TEST(MarkerTransfer, BitwiseTheSameAsSpreadingAndInterpolatingFieldByField) {
  const double Lx = 3.0, Ly = 2.0, Lz = 2.5;
  const auto L = face_lattices(12, 10, 9, Lx, Ly, Lz);
  const Markers m = markers(Lx, Ly, Lz);
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    Fields each(L), all(L);
    for (std::size_t c = 0; c < m.x.size(); ++c)
      for (int d = 0; d < 3; ++d) {
        std::vector<double> values;
        for (const auto& f : m.F[c]) values.push_back(f[d]);
        spread(L[d], Kernel::peskin4, m.x[c], values, each.f[d].data(), names[c]);
      }
    MarkerTransfer t(L, Kernel::peskin4);
    t.locate(pointers(m.x), names);
    t.spread(pointers(m.F), all.data());
    for (int d = 0; d < 3; ++d) EXPECT_EQ(all.f[d], each.f[d]) << "field " << d << ", " << threads << " threads";
    // Interpolate a field that differs per component and point (the spread forces themselves).
    std::vector<std::vector<Vec3>> U(m.x.size());
    std::vector<std::vector<Vec3>*> out;
    for (std::size_t c = 0; c < m.x.size(); ++c) U[c].resize(m.x[c].size()), out.push_back(&U[c]);
    t.interpolate({each.f[0].data(), each.f[1].data(), each.f[2].data()}, out);
    for (std::size_t c = 0; c < m.x.size(); ++c)
      for (int d = 0; d < 3; ++d) {
        std::vector<double> expected;
        interpolate(L[d], Kernel::peskin4, each.f[d].data(), m.x[c], expected, names[c]);
        for (std::size_t i = 0; i < m.x[c].size(); ++i)
          EXPECT_EQ(U[c][i][d], expected[i]) << "capsule " << c << " point " << i << " component " << d;
      }
  }
  omp_set_num_threads(1);
}

// restrict_locating_to (MPI slabs): a marker outside the band spreads nothing, anywhere, and one
// inside spreads exactly what it spreads without the band; a marker outside still gets its y
// support (the wall check and the slabs' halo check read it). Catches a far marker that keeps its
// x or z weights (it would add to the fields), a near one that loses them, and a band that drops
// the y support.
TEST(MarkerTransfer, AMarkerOutsideTheLocatingBandSpreadsNothing) {
  const double Lx = 3.0, Ly = 2.0, Lz = 2.5;
  const auto L = face_lattices(12, 10, 9, Lx, Ly, Lz);
  const Markers m = markers(Lx, Ly, Lz);  // |y| < Ly/4
  const double lo = -0.1, hi = 0.2;
  Markers near = m;  // the markers in the band only (the others' forces zero)
  std::size_t inside = 0, outside = 0;
  for (std::size_t c = 0; c < m.x.size(); ++c)
    for (std::size_t i = 0; i < m.x[c].size(); ++i) {
      const bool in = m.x[c][i].y >= lo && m.x[c][i].y < hi;
      if (!in) near.F[c][i] = Vec3{};
      (in ? inside : outside) += 1;
    }
  ASSERT_GT(inside, 5u);
  ASSERT_GT(outside, 5u);
  MarkerTransfer whole(L, Kernel::peskin4), band(L, Kernel::peskin4);
  whole.locate(pointers(m.x), names);
  band.restrict_locating_to(lo, hi);
  band.locate(pointers(m.x), names);
  Fields expected(L), got(L);
  whole.spread(pointers(near.F), expected.data());
  band.spread(pointers(m.F), got.data());  // every marker's force: the far ones must add nothing
  for (int d = 0; d < 3; ++d) EXPECT_EQ(got.f[d], expected.f[d]) << "field " << d;
  for (std::size_t k = 0; k < band.markers(); ++k)
    for (int d = 0; d < 3; ++d) {
      EXPECT_EQ(band.y_support(k, d).first, whole.y_support(k, d).first) << "marker " << k;
      EXPECT_EQ(band.y_support(k, d).count, whole.y_support(k, d).count) << "marker " << k;
    }
}

TEST(MarkerTransfer, TheThreeKernelsAndPeskin3) {
  // peskin3 has another support: the same comparison for one capsule, one component.
  const auto L = face_lattices(10, 12, 10, 2.0, 2.0, 2.0);
  const Markers m = markers(2.0, 2.0, 2.0);
  Fields each(L), all(L);
  std::vector<double> values;
  for (const auto& f : m.F[2]) values.push_back(f[1]);
  spread(L[1], Kernel::peskin3, m.x[2], values, each.f[1].data(), names[2]);
  MarkerTransfer t(L, Kernel::peskin3);
  const std::vector<std::vector<Vec3>> x{m.x[2]};
  std::vector<std::vector<Vec3>> F{m.F[2]};
  for (auto& f : F[0]) f.x = f.z = 0;
  t.locate(pointers(x), {names[2]});
  t.spread(pointers(F), all.data());
  EXPECT_EQ(all.f[1], each.f[1]);
  for (double v : all.f[0]) EXPECT_EQ(v, 0.0);
}

TEST(MarkerTransfer, RefusesAMarkerReachingThroughAWallAsSpreadDoes) {
  const double Lx = 3.0, Ly = 2.0, Lz = 2.5;
  const auto L = face_lattices(12, 10, 9, Lx, Ly, Lz);
  Markers m = markers(Lx, Ly, Lz);
  m.x[1][3].y = Ly / 2 - 0.05;  // within 2 h of the top wall
  std::string expected;
  try {
    std::vector<double> values(m.x[1].size(), 1.0);
    Fields f(L);
    spread(L[0], Kernel::peskin4, m.x[1], values, f.f[0].data(), names[1]);
  } catch (const NumericalError& e) {
    expected = e.what();
  }
  ASSERT_NE(expected.find("capsule 1 control point 3"), std::string::npos) << expected;
  MarkerTransfer t(L, Kernel::peskin4);
  try {
    t.locate(pointers(m.x), names);
    FAIL() << "no error";
  } catch (const NumericalError& e) {
    EXPECT_EQ(std::string(e.what()), expected);
  }
}

// A SpreadRecord lets the next locate_and_spread set back only the rows the last one reached.
// Fields spread with one must be bitwise those of a spread onto freshly filled fields, step after
// step with markers that move (rows left behind are set back), and whenever the record does not
// describe the fields: another set_to (also +0 against -0), other arrays, forget(), and a spread
// stopped by a marker in a wall (the fields were not set, so the record may not be trusted).
// Catches a reset that leaves last step's force on a row no marker reaches now, a row flag set on
// the wrong row, and a record trusted for fields it does not describe.
TEST(MarkerTransfer, ASpreadRecordSetsBackOnlyTheRowsReachedWithTheSameBits) {
  // A fine lattice and markers in a cluster (|x| < 0.4, |y| < 0.3): most rows are never reached,
  // and each move leaves the rows of the last step behind.
  const double Lx = 3.0, Ly = 2.0, Lz = 2.5;
  const auto L = face_lattices(24, 20, 18, Lx, Ly, Lz);
  Markers start = markers(Lx, Ly, Lz);
  for (auto& cap : start.x)
    for (auto& x : cap) x = {0.25 * x.x, 0.5 * x.y, x.z};
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    MarkerTransfer fresh(L, Kernel::peskin4), kept(L, Kernel::peskin4);
    Fields with_record(L), other(L);
    SpreadRecord record;
    auto expect_fresh = [&](const Markers& m, const std::array<double, 3>& drive, Fields& f, const char* what) {
      Fields reference(L);
      for (int d = 0; d < 3; ++d) reference.f[d].assign(reference.f[d].size(), 12345.0);  // anything: it is set
      fresh.locate_and_spread(pointers(m.x), names, pointers(m.F), reference.data(), drive);
      kept.locate_and_spread(pointers(m.x), names, pointers(m.F), f.data(), drive, &record);
      for (int d = 0; d < 3; ++d)
        for (std::size_t q = 0; q < f.f[d].size(); ++q)
          ASSERT_EQ(std::bit_cast<std::uint64_t>(f.f[d][q]), std::bit_cast<std::uint64_t>(reference.f[d][q]))
              << what << ", field " << d << " value " << q << ", " << threads << " threads";
    };
    Markers m = start;
    const std::array<double, 3> drive{0.25, 0.0, -0.5};
    for (int step = 0; step < 4; ++step) {  // markers moved by more than the kernel's width each time
      expect_fresh(m, drive, with_record, "moving markers");
      for (auto& cap : m.x)
        for (auto& x : cap) x.x = std::fmod(x.x + 0.9 + 1.5 * Lx, Lx) - Lx / 2;
    }
    expect_fresh(m, {0.25, -0.0, -0.5}, with_record, "another set_to (-0 for +0)");
    expect_fresh(m, drive, other, "other arrays");
    expect_fresh(m, drive, with_record, "back to the first arrays");
    record.forget();
    with_record.f[0].assign(with_record.f[0].size(), 7.0);  // written by someone else, then forgotten
    expect_fresh(m, drive, with_record, "after forget()");
    Markers wall = m;
    wall.x[1][3].y = Ly / 2 - 0.05;  // within 2 h of the top wall
    const std::array<double, 3> drive2{0.5, 0.0, -0.5};  // the stopped spread set nothing to it
    EXPECT_THROW(kept.locate_and_spread(pointers(wall.x), names, pointers(wall.F), with_record.data(), drive2, &record),
                 NumericalError);
    expect_fresh(m, drive2, with_record, "after a spread stopped by a wall");
  }
  omp_set_num_threads(1);
}
