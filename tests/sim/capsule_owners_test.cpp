// Which rank does a capsule's work (sim/capsule_owners.hpp), on 1-4 ranks: the owner is the rank of
// the centroid's level in fluid::Slab's blocks (clamped to the grid), and changes when the centroid
// crosses a slab boundary; share() gives every rank the owner's bits (signed zeros included, and
// whatever the other ranks held before); throw_first() throws the first capsule's error on every
// rank, a NumericalError where the owner's was one. Run by ctest as `mpirun -np P`.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "capsflow/core/error.hpp"
#include "capsflow/core/mpi_session.hpp"
#include "capsflow/fluid/grid.hpp"
#include "capsflow/fluid/slab.hpp"
#include "capsflow/sim/capsule_owners.hpp"

using namespace capsflow;

namespace {

// 12 levels over y in [-3, 3): h_y = 0.5.
const fluid::Grid kGrid(8, 12, 8, 4.0, 6.0, 4.0);

sim::Capsule at_height(double y) {
  sim::Capsule c;
  c.x = {Vec3{-0.5, y - 0.25, 0.0}, Vec3{0.5, y + 0.25, 0.0}, Vec3{0.0, y, 0.3}};  // centroid at height y
  return c;
}

}  // namespace

TEST(CapsuleOwners, TheRankOfTheCentroidsLevel) {
  const sim::CapsuleOwners owners(kGrid, MPI_COMM_WORLD);
  const fluid::Slab slab = fluid::Slab::of(kGrid, MPI_COMM_WORLD);
  for (int j = 0; j < kGrid.ny; ++j) {
    const double y = -3.0 + 0.5 * j + 0.25;  // inside level j
    int expected = 0;
    for (int q = 0; q < slab.ranks; ++q) {
      const ItemRange r = slab.levels_of(kGrid, q);
      if (j >= r.begin && j < r.end) expected = q;
    }
    EXPECT_EQ(owners.owner_of_height(y), expected) << "level " << j;
  }
  EXPECT_EQ(owners.owner_of_height(-7.0), 0);                      // below the grid: the bottom slab's
  EXPECT_EQ(owners.owner_of_height(9.0), owners.owner_of_height(2.9));  // above: the top slab's
  EXPECT_EQ(owners.owner_of_height(NAN), 0);                       // a broken capsule still has one owner
}

TEST(CapsuleOwners, ACapsuleThatCrossesASlabBoundaryChangesOwner) {
  sim::CapsuleOwners owners(kGrid, MPI_COMM_WORLD);
  std::vector<sim::Capsule> caps;
  caps.push_back(at_height(-2.9));
  caps.push_back(at_height(2.9));
  owners.assign(caps);
  const int ranks = mpi_size(MPI_COMM_WORLD);
  EXPECT_EQ(owners.owner(0), 0);
  EXPECT_EQ(owners.owner(1), owners.owner_of_height(2.9));
  if (ranks > 1) {
    EXPECT_GT(owners.owner(1), 0);
  }
  int owned = owners.owned();
  MPI_Allreduce(MPI_IN_PLACE, &owned, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  EXPECT_EQ(owned, 2);
  for (auto& p : caps[0].x) p.y += 5.8;  // the bottom capsule moves to the top slab
  owners.assign(caps);
  EXPECT_EQ(owners.owner(0), owners.owner(1));
}

TEST(CapsuleOwners, ShareGivesEveryRankTheOwnersBits) {
  sim::CapsuleOwners owners(kGrid, MPI_COMM_WORLD);
  std::vector<sim::Capsule> caps;
  for (double y : {-2.9, -1.1, 0.2, 1.4, 2.9}) caps.push_back(at_height(y));
  owners.assign(caps);
  const int rank = mpi_rank(MPI_COMM_WORLD);
  // What each capsule's owner computes; the others hold something else (another rank's stale value).
  auto truth = [](std::size_t c, std::size_t i, int d) {
    if (c == 1 && i == 0) return d == 0 ? 0.0 : -0.0;  // signed zeros survive
    return std::ldexp(1.0 + 0.1 * static_cast<double>(c) + 0.01 * static_cast<double>(i), d) / 3.0;
  };
  std::vector<std::vector<Vec3>> F(caps.size(), std::vector<Vec3>(4));
  std::vector<double> volume(caps.size()), energy(caps.size());
  for (std::size_t c = 0; c < caps.size(); ++c) {
    const bool own = owners.mine(c);
    for (std::size_t i = 0; i < 4; ++i)
      for (int d = 0; d < 3; ++d) F[c][i][d] = own ? truth(c, i, d) : 1e9 + rank;
    volume[c] = own ? 4.18879 + static_cast<double>(c) : -7.0;
    energy[c] = own ? 1.0 / (1.0 + static_cast<double>(c)) : 123.0;
  }
  owners.share([&](std::size_t c) { return c == 3 ? nullptr : &F[c]; }, {&volume, &energy});
  for (std::size_t c = 0; c < caps.size(); ++c) {
    if (c != 3)
      for (std::size_t i = 0; i < 4; ++i)
        for (int d = 0; d < 3; ++d) {
          const double want = truth(c, i, d);
          EXPECT_EQ(F[c][i][d], want) << "capsule " << c;
          EXPECT_EQ(std::signbit(F[c][i][d]), std::signbit(want)) << "capsule " << c;
        }
    EXPECT_EQ(volume[c], 4.18879 + static_cast<double>(c));
    EXPECT_EQ(energy[c], 1.0 / (1.0 + static_cast<double>(c)));
  }
  // A capsule left out is left as it is, on every rank.
  EXPECT_EQ(F[3][0][0], owners.mine(3) ? truth(3, 0, 0) : 1e9 + rank);
}

TEST(CapsuleOwners, TheFirstCapsulesErrorIsThrownOnEveryRank) {
  sim::CapsuleOwners owners(kGrid, MPI_COMM_WORLD);
  std::vector<sim::Capsule> caps;
  for (double y : {-2.9, 0.2, 2.9}) caps.push_back(at_height(y));
  owners.assign(caps);
  // Capsules 1 and 2 fail on their owners: capsule 1's error is the one every rank throws.
  std::vector<std::exception_ptr> errors(3);
  for (std::size_t c = 1; c < 3; ++c)
    if (owners.mine(c)) errors[c] = std::make_exception_ptr(NumericalError("capsule " + std::to_string(c) + " blew up"));
  try {
    owners.throw_first(errors);
    ADD_FAILURE() << "nothing thrown";
  } catch (const NumericalError& e) {
    EXPECT_EQ(std::string(e.what()), "capsule 1 blew up");
  }
  for (const auto& e : errors) EXPECT_FALSE(e);  // cleared: nothing comes back at the next step
  // No error anywhere: nothing thrown, on every rank.
  EXPECT_NO_THROW(owners.throw_first(errors));
  // Not a NumericalError (no retry can help): an error on every rank still, never a hang.
  if (owners.mine(0)) errors[0] = std::make_exception_ptr(std::runtime_error("out of memory"));
  EXPECT_THROW(owners.throw_first(errors), std::runtime_error);
}
