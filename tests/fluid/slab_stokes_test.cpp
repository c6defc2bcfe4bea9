// The slab Stokes solver on 1-4 MPI ranks against the threaded solver on the whole grid
// (stokes.hpp, itself checked against the discrete equations in stokes_test.cpp).
// Catches: a wrong transpose (levels or modes swapped, components mixed), a rank's modes solved
// with another rank's symbols or factorisations, the y-face above a slab not filled or the top wall
// not zero, the walls' part added at the wrong heights, a rank with no levels that hangs or writes,
// and grids that cannot be split accepted. Run by ctest as `mpirun -np P` for P = 1..4.
#include "capsflow/fluid/slab_stokes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "capsflow/core/error.hpp"
#include "capsflow/core/mpi_session.hpp"
#include "capsflow/fluid/stokes.hpp"
#include "pseudo_random.hpp"

using namespace capsflow;
using namespace capsflow::fluid;

namespace {

using test_fields::value_at;

StaggeredVector whole_force(const Grid& g) {
  StaggeredVector f(g);
  std::uint64_t salt = 1;
  for (auto* a : {&f.x, &f.y, &f.z}) {
    for (std::size_t i = 0; i < a->size(); ++i) (*a)[i] = value_at(i, salt);
    ++salt;
  }
  return f;
}

StaggeredVector slab_of(const Grid& g, const Slab& s, const StaggeredVector& whole) {
  StaggeredVector part = slab_vector(g, s);
  copy_slab_from_whole(g, s, Location::x_face, whole.x, part.x);
  copy_slab_from_whole(g, s, Location::y_face, whole.y, part.y);
  copy_slab_from_whole(g, s, Location::z_face, whole.z, part.z);
  return part;
}

// Largest |slab - whole| over the slab's points, relative to the whole field's largest value.
double difference(const Grid& g, const Slab& s, Location l, const RealArray& part, const RealArray& whole) {
  RealArray expected;
  copy_slab_from_whole(g, s, l, whole, expected);
  EXPECT_EQ(part.size(), expected.size());
  double scale = 0, d = 0;
  for (double v : whole) scale = std::max(scale, std::abs(v));
  for (std::size_t i = 0; i < part.size() && i < expected.size(); ++i) d = std::max(d, std::abs(part[i] - expected[i]));
  return scale > 0 ? d / scale : d;
}

struct Case {
  int nx, ny, nz;
  StokesCoefficients c;
  int threads;
};

std::string name(const Case& k) {
  return std::to_string(k.nx) + "x" + std::to_string(k.ny) + "x" + std::to_string(k.nz) + " alpha " +
         std::to_string(k.c.alpha) + ", " + std::to_string(k.threads) + " thread(s), " +
         std::to_string(mpi_size(MPI_COMM_WORLD)) + " rank(s)";
}

// Bitwise when every level of every field starts 64-byte aligned (the same FFTW codelets whatever
// the slab's first level): planes of a multiple of 8 points, half spectra of a multiple of 4 modes;
// to round-off otherwise.
double allowed(const Grid& g) {
  const std::size_t modes = static_cast<std::size_t>(g.nx) * (g.nz / 2 + 1);
  return g.plane() % 8 == 0 && modes % 4 == 0 ? 0.0 : 1e-13;
}

void expect_same_as_whole(const Case& k, const BaseFlow* base) {
  SCOPED_TRACE(name(k));
  const Grid g(k.nx, k.ny, k.nz, 4.0, 2.0, 3.0);
  const StaggeredVector f = whole_force(g);
  StokesSolver whole_solver(g, k.c, 1, Planning::estimate);
  FlowField whole(g);
  SlabStokesSolver solver(g, k.c, MPI_COMM_WORLD, k.threads, Planning::estimate);
  const Slab& s = solver.slab();
  FlowField part = slab_flow(g, s);
  if (base != nullptr) {
    whole_solver.solve(f, whole, *base);
    solver.solve(slab_of(g, s, f), part, *base);
  } else {
    whole_solver.solve_perturbation(f, whole.u, whole.p);
    solver.solve_perturbation(slab_of(g, s, f), part.u, part.p);
  }
  EXPECT_LE(difference(g, s, Location::x_face, part.u.x, whole.u.x), allowed(g));
  EXPECT_LE(difference(g, s, Location::y_face, part.u.y, whole.u.y), allowed(g));
  EXPECT_LE(difference(g, s, Location::z_face, part.u.z, whole.u.z), allowed(g));
  EXPECT_LE(difference(g, s, Location::centre, part.p, whole.p), allowed(g));
}

}  // namespace

TEST(SlabStokes, SlabsCoverTheLevelsAndModesOnce) {
  const Grid g(10, 18, 6, 4.0, 2.0, 3.0);
  const Slab s = Slab::of(g, MPI_COMM_WORLD);
  int levels = s.nj, first = s.j0;
  long modes = static_cast<long>(s.nm);
  int sum_levels = 0;
  long sum_modes = 0;
  MPI_Allreduce(&levels, &sum_levels, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  MPI_Allreduce(&modes, &sum_modes, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
  EXPECT_EQ(sum_levels, g.ny);
  EXPECT_EQ(sum_modes, 10 * (6 / 2 + 1));
  EXPECT_EQ(first, s.rank * s.level_block < g.ny ? s.rank * s.level_block : g.ny);
  EXPECT_EQ(s.levels(Location::y_face), s.nj > 0 ? s.nj + 1 : 0);
}

TEST(SlabStokes, PerturbationMatchesTheWholeGridSolve) {
  expect_same_as_whole({16, 12, 8, {0.0, 1.0}, 1}, nullptr);
  expect_same_as_whole({12, 18, 10, {0.0, 0.7}, 1}, nullptr);  // 18 levels: the last rank holds fewer
}

TEST(SlabStokes, RanksWithoutLevelsJoinAndTheRestAgree) {
  // 6 levels on 4 ranks: blocks of 2, so rank 3 holds none; 9 modes on 4 ranks: rank 3 holds none.
  expect_same_as_whole({8, 6, 8, {0.0, 1.0}, 1}, nullptr);
  expect_same_as_whole({3, 7, 4, {0.0, 1.0}, 1}, nullptr);
}

TEST(SlabStokes, OddPlanesAgreeToRoundOff) {
  expect_same_as_whole({10, 7, 9, {0.0, 1.0}, 1}, nullptr);
  expect_same_as_whole({9, 10, 8, {0.0, 1.0}, 2}, nullptr);  // 45 modes a level: component blocks padded
}

TEST(SlabStokes, NavierStokesCoefficientsAndThreadsPerRank) {
  expect_same_as_whole({16, 12, 8, {40.0, 0.5}, 1}, nullptr);
  expect_same_as_whole({16, 12, 8, {40.0, 0.5}, 2}, nullptr);
  expect_same_as_whole({12, 18, 10, {0.0, 1.0}, 3}, nullptr);
}

TEST(SlabStokes, WallsOfShearAndPoiseuilleAtTheRightHeights) {
  const BaseFlow shear = BaseFlow::shear();
  const BaseFlow poiseuille = BaseFlow::poiseuille(2.0);
  const BaseFlow couette = BaseFlow::couette_poiseuille(2.0, -0.3, 1.1, 0.4);
  expect_same_as_whole({16, 12, 8, {0.0, 1.0}, 1}, &shear);
  expect_same_as_whole({16, 12, 8, {0.0, 1.0}, 2}, &poiseuille);
  expect_same_as_whole({12, 18, 10, {0.0, 1.0}, 1}, &couette);
}

TEST(SlabStokes, MemoryPerRankFallsWithTheRanks) {
  const Grid g(16, 12, 8, 4.0, 2.0, 3.0);
  SlabStokesSolver solver(g, {0.0, 1.0}, MPI_COMM_WORLD, 1, Planning::estimate);
  FlowField part = slab_flow(g, solver.slab());
  solver.solve(slab_of(g, solver.slab(), whole_force(g)), part);
  // The factorisations, spectra and buffers are of this rank's modes and levels only: memory per
  // rank falls as 1/P (within the rounding of the blocks: 12 levels and 80 modes here).
  SlabStokesSolver alone(g, {0.0, 1.0}, MPI_COMM_SELF, 1, Planning::estimate);
  const int P = mpi_size(MPI_COMM_WORLD);
  EXPECT_LE(static_cast<double>(solver.memory_bytes()), 1.2 * static_cast<double>(alone.memory_bytes()) / P);
}

TEST(SlabStokes, GridsThatCannotBeSplitAreRefusedWithTheirSizes) {
  const int P = mpi_size(MPI_COMM_WORLD);
  if (P < 3) GTEST_SKIP() << "needs more ranks than the 2 levels of the grid";
  const Grid g(8, 2, 8, 4.0, 2.0, 3.0);
  try {
    SlabStokesSolver solver(g, {0.0, 1.0}, MPI_COMM_WORLD, 1, Planning::estimate);
    ADD_FAILURE() << "a grid of 2 levels was split into " << P << " slabs";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("grid.cells[1]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("has 2"), std::string::npos) << e.what();
  }
}
