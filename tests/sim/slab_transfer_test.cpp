// The immersed-boundary transfer on MPI slabs (ib::MarkerTransfer with level windows, fluid::SlabHalo)
// against the transfer on the whole grid, on 1-4 ranks: spreading writes each rank's own levels
// with bitwise the whole grid's sums; the halo brings each rank the levels its markers' kernels
// read, from several ranks when slabs are thinner than the kernel; interpolation by the rank that
// holds a marker's cell, summed over ranks, is bitwise the whole grid's.
// Catches: a window off by one level (the y-faces' lattice starts at the first interior face), a
// rank writing levels it does not own, a halo level from the wrong rank or missing at a wall, a
// marker interpolated by no rank or by two, and a halo too thin going unnoticed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "capsflow/core/error.hpp"
#include "capsflow/core/mpi_session.hpp"
#include "capsflow/fluid/slab.hpp"
#include "capsflow/fluid/slab_halo.hpp"
#include "capsflow/ib/kernels.hpp"
#include "capsflow/ib/marker_transfer.hpp"
#include "capsflow/sim/face_lattices.hpp"

using namespace capsflow;
using namespace capsflow::fluid;

namespace {

// The same pseudo-random numbers on every rank, from the index alone, in [-1, 1).
double value_at(std::uint64_t i, std::uint64_t salt) {
  std::uint64_t z = i * 0x9E3779B97F4A7C15ull + salt * 0xD1B54A32D192ED03ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53 * 2.0 - 1.0;
}

StaggeredVector whole_field(const Grid& g, std::uint64_t salt) {
  StaggeredVector f(g);
  for (auto* a : {&f.x, &f.y, &f.z}) {
    for (std::size_t i = 0; i < a->size(); ++i) (*a)[i] = value_at(i, salt);
    ++salt;
  }
  // No velocity on the walls' y-faces, as the solvers give.
  std::fill(f.y.begin(), f.y.begin() + static_cast<std::ptrdiff_t>(g.plane()), 0.0);
  std::fill(f.y.end() - static_cast<std::ptrdiff_t>(g.plane()), f.y.end(), 0.0);
  return f;
}

// Three "capsules" of markers anywhere their kernel stays off the walls, some on slab boundaries.
struct Markers {
  std::vector<std::vector<Vec3>> x, force, velocity;
  std::vector<std::string> names;
};

Markers markers(const Grid& g, double reach) {
  Markers m;
  const double y_lo = -g.ly / 2 + reach, y_hi = g.ly / 2 - reach;
  std::uint64_t n = 0;
  for (int c = 0; c < 3; ++c) {
    m.x.emplace_back();
    m.force.emplace_back();
    for (int i = 0; i < 40 + 7 * c; ++i, ++n) {
      double y = y_lo + (y_hi - y_lo) * 0.5 * (1 + value_at(n, 11));
      if (i % 5 == 0) y = std::clamp(-g.ly / 2 + g.hy * std::round((y + g.ly / 2) / g.hy), y_lo, y_hi);  // on a cell face
      m.x[c].push_back({g.lx / 2 * value_at(n, 12), y, g.lz / 2 * value_at(n, 13)});
      m.force[c].push_back({value_at(n, 14), value_at(n, 15), value_at(n, 16)});
    }
    m.velocity.emplace_back(m.x[c].size(), Vec3{0, 0, 0});
    m.names.push_back("capsule " + std::to_string(c) + " control point");
  }
  return m;
}

std::vector<const std::vector<Vec3>*> views(const std::vector<std::vector<Vec3>>& s) {
  std::vector<const std::vector<Vec3>*> v;
  for (const auto& a : s) v.push_back(&a);
  return v;
}

std::array<ib::Lattice, 3> lattices(const Grid& g) {
  ib::Lattice L[3];
  sim::make_face_lattices(g, L);
  return {L[0], L[1], L[2]};
}

// The y-face lattice holds the interior faces: its level j is the field's level j + 1.
std::array<ib::LevelWindow, 3> windows(int centre_first, int centre_count, int face_first, int face_count) {
  return {ib::LevelWindow{centre_first, centre_count}, ib::LevelWindow{face_first - 1, face_count},
          ib::LevelWindow{centre_first, centre_count}};
}

struct Case {
  int nx, ny, nz;
  ib::Kernel kernel;
};

std::string name(const Case& k) {
  return std::to_string(k.nx) + "x" + std::to_string(k.ny) + "x" + std::to_string(k.nz) + ", " +
         std::string(k.kernel == ib::Kernel::peskin4 ? "peskin4" : "peskin3") + ", " +
         std::to_string(mpi_size(MPI_COMM_WORLD)) + " rank(s)";
}

int halo_of(ib::Kernel k) { return static_cast<int>(std::ceil(ib::support_half_width(k))) + 1; }

void expect_spread_matches(const Case& k) {
  SCOPED_TRACE(name(k));
  const Grid g(k.nx, k.ny, k.nz, 4.0, 2.0, 3.0);
  const double reach = ib::support_half_width(k.kernel) * g.hy + 1e-9;
  const Markers m = markers(g, reach);
  const std::array<double, 3> drive{0.25, 0.0, 0.0};
  ib::MarkerTransfer whole(lattices(g), k.kernel);
  StaggeredVector f(g);
  whole.locate_and_spread(views(m.x), m.names, views(m.force), {f.x.data(), f.y.data() + g.plane(), f.z.data()}, drive);

  const Slab s = Slab::of(g, MPI_COMM_WORLD);
  ib::MarkerTransfer part(lattices(g), k.kernel);
  part.restrict_spreading_to(windows(s.j0, s.nj, s.j0, s.nj));  // own levels only (not the copy of the face above)
  StaggeredVector fs = slab_vector(g, s);
  part.locate_and_spread(views(m.x), m.names, views(m.force), {fs.x.data(), fs.y.data(), fs.z.data()}, drive);
  const std::size_t first = g.plane() * s.j0, own = g.plane() * s.nj;
  for (std::size_t q = 0; q < own; ++q) {
    ASSERT_EQ(fs.x[q], f.x[first + q]) << "x-face value " << q << " of the slab";
    ASSERT_EQ(fs.y[q], f.y[first + q]) << "y-face value " << q << " of the slab";
    ASSERT_EQ(fs.z[q], f.z[first + q]) << "z-face value " << q << " of the slab";
  }
}

void expect_interpolation_matches(const Case& k) {
  SCOPED_TRACE(name(k));
  const Grid g(k.nx, k.ny, k.nz, 4.0, 2.0, 3.0);
  const double reach = ib::support_half_width(k.kernel) * g.hy + 1e-9;
  Markers m = markers(g, reach);
  const StaggeredVector u = whole_field(g, 21);
  ib::MarkerTransfer whole(lattices(g), k.kernel);
  whole.locate(views(m.x), m.names);
  std::vector<std::vector<Vec3>> expected = m.velocity;
  std::vector<std::vector<Vec3>*> out;
  for (auto& v : expected) out.push_back(&v);
  whole.interpolate({u.x.data(), u.y.data() + g.plane(), u.z.data()}, out);

  const Slab s = Slab::of(g, MPI_COMM_WORLD);
  const int halo = halo_of(k.kernel);
  const SlabHalo hx(g, s, MPI_COMM_WORLD, Location::x_face, halo, halo);
  const SlabHalo hy(g, s, MPI_COMM_WORLD, Location::y_face, halo, halo);
  const SlabHalo hz(g, s, MPI_COMM_WORLD, Location::z_face, halo, halo);
  StaggeredVector us = slab_vector(g, s);
  copy_slab_from_whole(g, s, Location::x_face, u.x, us.x);
  copy_slab_from_whole(g, s, Location::y_face, u.y, us.y);
  copy_slab_from_whole(g, s, Location::z_face, u.z, us.z);
  RealArray gx, gy, gz;
  hx.fill(us.x, gx);
  hy.fill(us.y, gy);
  hz.fill(us.z, gz);

  ib::MarkerTransfer part(lattices(g), k.kernel);
  part.locate(views(m.x), m.names);
  // A marker is interpolated by the rank that holds its cell.
  std::vector<char> mine;
  for (const auto& set : m.x)
    for (const Vec3& x : set) {
      const int cell = std::clamp(static_cast<int>(std::floor((x.y + g.ly / 2) / g.hy)), 0, g.ny - 1);
      mine.push_back(cell >= s.j0 && cell < s.j0 + s.nj ? 1 : 0);
    }
  std::vector<std::vector<Vec3>> got = m.velocity;
  out.clear();
  for (auto& v : got) out.push_back(&v);
  part.interpolate({gx.data(), gy.data(), gz.data()}, windows(hx.first(), hx.levels(), hy.first(), hy.levels()), mine, out);
  // Every marker by exactly one rank; the others' zeros add nothing (x + 0 = x).
  std::vector<int> owners(mine.begin(), mine.end()), counted(mine.size());
  MPI_Allreduce(owners.data(), counted.data(), static_cast<int>(owners.size()), MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  for (std::size_t q = 0; q < counted.size(); ++q) EXPECT_EQ(counted[q], 1) << "marker " << q;
  for (auto& set : got)
    MPI_Allreduce(MPI_IN_PLACE, set.data(), static_cast<int>(3 * set.size()), MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  for (std::size_t c = 0; c < got.size(); ++c)
    for (std::size_t i = 0; i < got[c].size(); ++i)
      for (int d = 0; d < 3; ++d) ASSERT_EQ(got[c][i][d], expected[c][i][d]) << "capsule " << c << " marker " << i << " component " << d;
}

}  // namespace

TEST(SlabHalo, BringsTheLevelsAroundEachSlabFromTheirOwners) {
  for (int ny : {12, 7, 5}) {
    const Grid g(6, ny, 4, 4.0, 2.0, 3.0);
    const Slab s = Slab::of(g, MPI_COMM_WORLD);
    const StaggeredVector u = whole_field(g, 5);
    for (auto [below, above] : {std::pair{0, 0}, std::pair{1, 1}, std::pair{3, 3}, std::pair{2, 5}})
      for (Location l : {Location::x_face, Location::y_face, Location::centre}) {
        SCOPED_TRACE("ny " + std::to_string(ny) + ", halo " + std::to_string(below) + "/" + std::to_string(above) +
                     ", location " + std::to_string(static_cast<int>(l)));
        const RealArray& whole = l == Location::y_face ? u.y : u.x;
        RealArray part;
        copy_slab_from_whole(g, s, l, whole, part);
        const SlabHalo halo(g, s, MPI_COMM_WORLD, l, below, above);
        RealArray ghosted;
        halo.fill(part, ghosted);
        ASSERT_EQ(ghosted.size(), halo.size());
        if (s.nj == 0) {
          EXPECT_EQ(halo.levels(), 0);
          continue;
        }
        const int top = g.levels(l);
        EXPECT_EQ(halo.first(), std::max(0, s.j0 - below));
        const bool holds_top_face = l == Location::y_face && s.j0 + s.nj == g.ny;
        EXPECT_EQ(halo.first() + halo.levels(), std::min(top, s.j0 + s.nj + (holds_top_face ? 1 : 0) + above));
        for (std::size_t q = 0; q < ghosted.size(); ++q)
          ASSERT_EQ(ghosted[q], whole[g.plane() * halo.first() + q]) << "ghosted value " << q;
      }
  }
}

TEST(SlabTransfer, SpreadingWritesEachRanksLevelsWithTheWholeGridsSums) {
  expect_spread_matches({16, 12, 12, ib::Kernel::peskin4});
  expect_spread_matches({10, 8, 6, ib::Kernel::peskin4});  // 2 levels per rank on 4 ranks: thinner than the kernel
  expect_spread_matches({12, 9, 8, ib::Kernel::peskin3});
}

TEST(SlabTransfer, InterpolationByTheOwnerOfTheCellIsTheWholeGrids) {
  expect_interpolation_matches({16, 12, 12, ib::Kernel::peskin4});
  expect_interpolation_matches({10, 8, 6, ib::Kernel::peskin4});
  expect_interpolation_matches({12, 9, 8, ib::Kernel::peskin3});
}

TEST(SlabTransfer, AHaloTooThinIsAnErrorNotAWrongVelocity) {
  if (mpi_size(MPI_COMM_WORLD) < 2) GTEST_SKIP() << "one rank holds every level";
  const Grid g(16, 12, 12, 4.0, 2.0, 3.0);
  Markers m = markers(g, 2 * g.hy + 1e-9);
  const Slab s = Slab::of(g, MPI_COMM_WORLD);
  const SlabHalo hx(g, s, MPI_COMM_WORLD, Location::x_face, 0, 0);
  const SlabHalo hy(g, s, MPI_COMM_WORLD, Location::y_face, 0, 0);
  StaggeredVector us = slab_vector(g, s);
  RealArray gx, gy, gz;
  hx.fill(us.x, gx);
  hy.fill(us.y, gy);
  hx.fill(us.z, gz);
  ib::MarkerTransfer part(lattices(g), ib::Kernel::peskin4);
  part.locate(views(m.x), m.names);
  std::vector<char> all(part.markers(), 1);  // every marker here, but only own levels held
  std::vector<std::vector<Vec3>*> out;
  for (auto& v : m.velocity) out.push_back(&v);
  EXPECT_THROW(part.interpolate({gx.data(), gy.data(), gz.data()}, windows(hx.first(), hx.levels(), hy.first(), hy.levels()),
                                all, out),
               NumericalError);
}
