// The coupled step with the fluid on MPI slabs (sim/slab_coupling.hpp) against the whole-grid
// step, on 1-4 ranks: the capsules' control points bitwise the same after every step, for one
// capsule in shear and in Poiseuille flow, for a pair that meets across slab boundaries and for the
// shipped small suspension; with a viscosity contrast; the
// row of fluid.csv bitwise; checkpoints that are the whole grid's and resume on any number of
// ranks; what slabs do not support yet refused with the key. Run by ctest as `mpirun -np P`.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "capsflow/config/loader.hpp"
#include "capsflow/core/error.hpp"
#include "capsflow/core/mpi_session.hpp"
#include "capsflow/fluid/base_flow.hpp"
#include "capsflow/fluid/diagnostics.hpp"
#include "capsflow/sim/simulation.hpp"
#include "small_cases.hpp"

using namespace capsflow;

namespace {

config::Config small(std::vector<std::string> o) {
  o.push_back("solver.fft_planning=\"estimate\"");  // the same plans in every process
  return test_cases::small_builtin(o);
}

void expect_same_steps(const config::Config& cfg, int steps, int threads) {
  sim::Simulation whole(cfg, threads);
  sim::Simulation slabs(cfg, threads, std::nullopt, MPI_COMM_WORLD);
  ASSERT_NE(slabs.slab(), nullptr);
  for (int n = 1; n <= steps; ++n) {
    whole.step();
    slabs.step();
    for (std::size_t c = 0; c < whole.capsules().size(); ++c) {
      const auto& a = whole.capsules()[c];
      const auto& b = slabs.capsules()[c];
      ASSERT_EQ(a.x.size(), b.x.size());
      for (std::size_t i = 0; i < a.x.size(); ++i)
        for (int d = 0; d < 3; ++d)
          ASSERT_EQ(a.x[i][d], b.x[i][d]) << "step " << n << ", capsule " << c << ", control point " << i << ", axis " << d
                                          << ", " << mpi_size(MPI_COMM_WORLD) << " rank(s)";
    }
  }
  EXPECT_EQ(slabs.time(), whole.time());
  // fluid.csv's row: bitwise (per-level sums gathered and added in level order).
  const fluid::FluidDiagnostics a = whole.fluid_diagnostics(), b = slabs.fluid_diagnostics();
  EXPECT_EQ(fluid::fluid_csv_row(a), fluid::fluid_csv_row(b));
  EXPECT_EQ(a.kinetic_energy, b.kinetic_energy);
  EXPECT_EQ(a.max_divergence, b.max_divergence);
}

// Two spheres of 320 elements in the shear flow of an 8a box on 24^3 cells, centred at c0 and c1.
config::Config sphere_pair(const std::string& c0, const std::string& c1) {
  return config::build(config::load_string(
      "[[capsule]]\n[[capsule]]\n", "a pair",
      {"domain.size=[8.0, 8.0, 8.0]", "grid.cells=[24, 24, 24]", "time.t_end=1.0", "solver.fft_planning=\"estimate\"",
       "capsule[0].level=2", "capsule[1].level=2", "capsule[0].center=" + c0, "capsule[1].center=" + c1}));
}

void expect_same_positions(const sim::Simulation& a, const sim::Simulation& b, const std::string& when) {
  for (std::size_t c = 0; c < a.capsules().size(); ++c)
    for (std::size_t i = 0; i < a.capsules()[c].x.size(); ++i)
      for (int d = 0; d < 3; ++d)
        ASSERT_EQ(a.capsules()[c].x[i][d], b.capsules()[c].x[i][d]) << when << ", capsule " << c << ", control point " << i;
}

}  // namespace

TEST(SlabSimulation, OneCapsuleInShearMovesAsOnTheWholeGrid) {
  expect_same_steps(small({}), 6, 1);
}

TEST(SlabSimulation, NavierStokesAtThePapersReynoldsNumber) {
  expect_same_steps(small({"flow.Re=0.001"}), 5, 1);                                   // backward Euler
  expect_same_steps(small({"flow.Re=1.0", "flow.initial=\"rest\""}), 4, 2);           // Crank-Nicolson, impulsive start
}

TEST(SlabSimulation, TheVelocityCorrections) {
  expect_same_steps(small({"ib.velocity_correction=\"smoothing\""}), 4, 1);
  expect_same_steps(small({"ib.velocity_correction=\"full\""}), 4, 1);
  expect_same_steps(small({"ib.velocity_correction=\"full\"", "flow.Re=0.001"}), 3, 2);
  expect_same_steps(small({"ib.velocity_correction=\"smoothing\"", "flow.base=\"poiseuille\"", "flow.Re=0.001"}), 4, 1);
}

// A viscosity contrast in Stokes and Navier-Stokes flow: the indicator built on each rank's levels (its normals
// spread there, the face above from the next rank, the Poisson solve on slabs, the walls' mean from
// two ranks), mu averaged to the edges across the slab boundaries, and the GMRES on slabs with dot
// products gathered in level order: the whole grid's iterations and capsule, bit for bit. Catches:
// an indicator's level missing or doubled at a slab boundary, an edge of mu averaged without the
// level below, a dot product of one rank's levels (another iteration count), a rank's mu not in
// the layout the solver reads. Also with two threads per rank and with two capsules of different
// ratios (mu = 1 + sum of the excesses), and the viscosity in the Krylov counters.
TEST(SlabSimulation, AViscosityContrast) {
  expect_same_steps(small({"capsule[0].viscosity_ratio=5.0"}), 3, 1);
  // Navier-Stokes: the explicit half with mu (Crank-Nicolson), and the implicit half's GMRES with
  // alpha = Re/dt; backward Euler at the paper's Re (Fig. 8: Re = 0.01, lambda = 2).
  expect_same_steps(small({"capsule[0].viscosity_ratio=2.0", "flow.Re=1.0"}), 3, 1);
  expect_same_steps(small({"capsule[0].viscosity_ratio=2.0", "flow.Re=0.01"}), 2, 2);
  expect_same_steps(small({"capsule[0].viscosity_ratio=0.2", "ib.velocity_correction=\"full\""}), 2, 2);
  const auto pair = config::build(config::load_string(
      "[[capsule]]\n[[capsule]]\n", "a pair",
      {"domain.size=[8.0, 8.0, 8.0]", "grid.cells=[24, 24, 24]", "time.t_end=1.0", "solver.fft_planning=\"estimate\"",
       "capsule[0].level=2", "capsule[1].level=2", "capsule[0].center=[-1.5, 0.6, 0.0]",
       "capsule[1].center=[1.5, -0.6, 0.0]", "capsule[0].viscosity_ratio=3.0", "capsule[1].viscosity_ratio=0.5"}));
  expect_same_steps(pair, 2, 1);
  sim::Simulation whole(pair, 1), slabs(pair, 1, std::nullopt, MPI_COMM_WORLD);
  whole.step();
  slabs.step();
  EXPECT_TRUE(slabs.variable_viscosity());
  EXPECT_GT(slabs.last_krylov_iterations(), 1);
  EXPECT_EQ(slabs.last_krylov_iterations(), whole.last_krylov_iterations());
}

TEST(SlabSimulation, PoiseuilleAndTwoThreadsPerRank) {
  expect_same_steps(small({"flow.base=\"poiseuille\"", "capsule[0].center=[0.0, 1.3, 0.0]"}), 4, 2);
}

// flow.drive = "flow_rate": the pressure gradient that holds the flow rate, from the flow rate summed
// level by level across the slabs, is the whole grid's bit for bit, and so are the capsule and the
// row of fluid.csv, in Stokes flow and at Re = 0.001; the flow rate is held to round-off. Catches: a flow rate of this rank's
// levels only, the response added at the wrong levels, a control left at Stokes coefficients.
TEST(SlabSimulation, AHeldFlowRate) {
  for (const char* re : {"flow.Re=0.0", "flow.Re=0.001"}) {
    SCOPED_TRACE(re);
    const auto cfg = small({"flow.base=\"poiseuille\"", "flow.drive=\"flow_rate\"", re, "capsule[0].center=[0.0, 1.3, 0.0]"});
    expect_same_steps(cfg, 4, 1);
    sim::Simulation whole(cfg, 1);
    sim::Simulation slabs(cfg, 1, std::nullopt, MPI_COMM_WORLD);
    for (int n = 0; n < 3; ++n) {
      whole.step();
      slabs.step();
      ASSERT_EQ(whole.base().drive, slabs.base().drive) << "step " << n + 1;
    }
    EXPECT_NE(whole.base().drive, fluid::BaseFlow::poiseuille(cfg.domain.size[1]).drive);  // the capsule changed it
    EXPECT_NEAR(slabs.fluid_diagnostics().flow_rate, *slabs.held_flow_rate(), 1e-12 * *slabs.held_flow_rate());
  }
}

// The shipped small suspension (6 red cells of 320 elements in a 32 x 16 x 32 box, Navier-Stokes at
// Re = 0.001, repulsion, separation, volume correction) on 1-4 ranks: 16 levels in slabs of 16, 8,
// 6 and 4, thinner than the kernel's halo on 4 ranks, the cells spread over all of them.
TEST(SlabSimulation, TheSmallSuspension) {
  const auto cfg = config::build(config::load_file(std::string(CAPSFLOW_SOURCE_DIR) + "/examples/suspension_small.toml",
                                                   {"solver.fft_planning=\"estimate\""}));
  expect_same_steps(cfg, 3, 1);
}

TEST(SlabSimulation, APairAcrossSlabBoundaries) {
  // Two spheres sheared past each other at y = -+0.6: each spans several slabs on 3-4 ranks.
  expect_same_steps(sphere_pair("[-1.5, 0.6, 0.0]", "[1.5, -0.6, 0.0]"), 4, 1);
}

// The capsules owned by ranks (sim/capsule_owners.hpp): two spheres pressed together across the
// slab boundary at y = 0, within the separation's gap and the repulsion's range from the start,
// with the volume correction on. Each rank computes the forces, pushes, displacements and volume
// correction of its own capsules only, and every rank ends every step with the bits of one
// process: the control points, the forces and the rows' per-capsule records (energy, contact
// force, the corrections' shifts). The pair drifts upwards in these steps and the upper sphere's
// centroid crosses y = 0 at the third, so on 2 and 4 ranks (a slab boundary there) it changes owner. Catches: a result
// computed by a non-owner left unshared, the separation's displacements applied on the owner only,
// a neighbour missed because its samples were not computed on the owner's rank.
TEST(SlabSimulation, CapsulesOwnedByRanksGiveTheBitsOfOneProcess) {
  const config::Config pair = sphere_pair("[0.0, -0.006, 0.0]", "[0.3, -2.056, 0.0]");
  sim::Simulation whole(pair, 1);
  sim::Simulation slabs(pair, 1, std::nullopt, MPI_COMM_WORLD);
  const int ranks = mpi_size(MPI_COMM_WORLD);
  std::vector<int> owners_of_upper;
  for (int n = 1; n <= 6; ++n) {
    whole.step();
    slabs.step();
    expect_same_positions(whole, slabs, "step " + std::to_string(n));
    for (std::size_t c = 0; c < 2; ++c)
      for (std::size_t i = 0; i < whole.capsules()[c].F.size(); ++i)
        for (int d = 0; d < 3; ++d)
          ASSERT_EQ(whole.capsules()[c].F[i][d], slabs.capsules()[c].F[i][d]) << "step " << n << ", capsule " << c;
    const auto a = whole.capsule_rows(), b = slabs.capsule_rows();
    for (std::size_t c = 0; c < 2; ++c) {
      EXPECT_EQ(a[c].energy, b[c].energy) << "step " << n << ", capsule " << c;
      EXPECT_EQ(a[c].max_force, b[c].max_force);
      EXPECT_EQ(a[c].contact_force, b[c].contact_force);
      EXPECT_EQ(a[c].volume_shift, b[c].volume_shift);
      EXPECT_EQ(a[c].contact_shift, b[c].contact_shift);
    }
    // Every capsule has one owner.
    int owned = slabs.owners().owned();
    MPI_Allreduce(MPI_IN_PLACE, &owned, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
    EXPECT_EQ(owned, 2);
    owners_of_upper.push_back(slabs.owners().owner(0));
  }
  EXPECT_GT(whole.capsule_rows()[0].contact_shift, 0.0);   // the separation worked
  EXPECT_GT(whole.capsule_rows()[0].contact_force, 0.0);   // and the repulsion
  if (ranks == 2 || ranks == 4) {
    EXPECT_EQ(owners_of_upper.front(), ranks / 2 - 1);  // its centroid below y = 0 at the start
    EXPECT_EQ(owners_of_upper.back(), ranks / 2);       // above it later: the slab above owns it
  }
}

// A checkpoint of the whole-grid run resumes on P ranks and one written on P ranks (on rank 0, the
// whole fields gathered) resumes on the whole grid: the same file either way.
TEST(SlabSimulation, CheckpointsAreTheWholeGridsAndResumeOnAnyNumberOfRanks) {
  for (const char* re : {"flow.Re=0.0", "flow.Re=0.001"}) {
  SCOPED_TRACE(re);
  const config::Config cfg = small({re});
  sim::Simulation whole(cfg, 1);
  sim::Simulation slabs(cfg, 1, std::nullopt, MPI_COMM_WORLD);
  for (int n = 0; n < 3; ++n) whole.step(), slabs.step();
  const io::Checkpoint from_whole = whole.save_state("fingerprint");
  const io::Checkpoint from_slabs = slabs.save_state("fingerprint");  // collective
  const bool root = mpi_rank(MPI_COMM_WORLD) == 0;
  ASSERT_EQ(from_whole.arrays.size(), from_slabs.arrays.size());
  for (std::size_t a = 0; a < from_whole.arrays.size(); ++a) {
    EXPECT_EQ(from_whole.arrays[a].first, from_slabs.arrays[a].first);
    const bool flow = sim::SlabCoupling::field_location(from_whole.arrays[a].first).has_value();
    if (root || !flow) EXPECT_EQ(from_whole.arrays[a].second, from_slabs.arrays[a].second) << from_whole.arrays[a].first;
    else EXPECT_TRUE(from_slabs.arrays[a].second.empty()) << from_slabs.arrays[a].first << " on rank > 0";
  }
  // 1 -> P: a fresh slab run from the whole run's checkpoint, three more steps beside the whole run.
  sim::Simulation resumed(cfg, 1, std::nullopt, MPI_COMM_WORLD);
  resumed.restore_state(from_whole);
  EXPECT_EQ(fluid::fluid_csv_row(resumed.fluid_diagnostics()), fluid::fluid_csv_row(whole.fluid_diagnostics()));
  for (int n = 0; n < 3; ++n) whole.step(), resumed.step();
  expect_same_positions(whole, resumed, "resumed on slabs");
  // P -> 1: rank 0's file resumes on the whole grid.
  if (root) {
    sim::Simulation back(cfg, 1);
    back.restore_state(from_slabs);
    for (int n = 0; n < 3; ++n) back.step();
    expect_same_positions(whole, back, "resumed on the whole grid");
  }
  }
}

// The in-memory state for retries holds each rank's own slab: a retry from it (Navier-Stokes, its
// advection history included) goes on as on the whole grid.
TEST(SlabSimulation, ARetryFromTheStateInMemoryGoesOnAsOnTheWholeGrid) {
  const config::Config cfg = small({"flow.Re=0.001"});
  sim::Simulation whole(cfg, 1);
  sim::Simulation slabs(cfg, 1, std::nullopt, MPI_COMM_WORLD);
  for (int n = 0; n < 2; ++n) whole.step(), slabs.step();
  io::Checkpoint whole_spare, slab_spare;
  whole.save_state_into(whole_spare, "x");
  slabs.save_state_into(slab_spare, "x");
  for (int n = 0; n < 2; ++n) whole.step(), slabs.step();
  ASSERT_TRUE(whole.retry_finer(whole_spare));
  ASSERT_TRUE(slabs.retry_finer(slab_spare));
  EXPECT_EQ(slabs.substeps(), whole.substeps());
  for (int n = 0; n < 3; ++n) whole.step(), slabs.step();
  expect_same_positions(whole, slabs, "after a retry");
  EXPECT_EQ(fluid::fluid_csv_row(whole.fluid_diagnostics()), fluid::fluid_csv_row(slabs.fluid_diagnostics()));
}

// A whole-grid state handed to a slab run (a restore that is not a checkpoint file) is refused.
TEST(SlabSimulation, WhatSlabsDoNotDoYetIsRefused) {
  sim::Simulation s(small({}), 1, std::nullopt, MPI_COMM_WORLD);
  EXPECT_THROW(s.start_from(s.save_state("x"), "another run"), UnsupportedError);
}
