// `mpirun -np P capsflow run` and `resume` as a user meets them (issue #16): the run directory of P
// ranks is the one run of one process, bitwise (capsules.csv, fluid.csv, the checkpoint), a run of
// one process resumes on P ranks as if never stopped, and what ranks do not do yet is refused before
// any run directory exists, with the key. Catches: a rank that writes files, followers that go out
// of step with rank 0 (a hang: the test's timeout), a checkpoint of slab parts, and runs that
// silently ignore their ranks.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "shell.hpp"
#include "scratch_dir.hpp"

namespace fs = std::filesystem;

namespace {

using capsflow_tests::Result;
using capsflow_tests::shell;

// OpenMPI as root in a container, one thread per rank, a time limit against a hang.
Result on_ranks(int ranks, const std::string& args) {
  return shell("env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl_vader_single_copy_mechanism=none "
               "OMP_NUM_THREADS=1 timeout 240 " MPIEXEC " -np " + std::to_string(ranks) + " --oversubscribe " CAPSFLOW_EXE " " +
               args);
}

Result alone(const std::string& args) { return shell("env OMP_NUM_THREADS=1 " CAPSFLOW_EXE " " + args); }

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The built-in case, small, with FFT plans that are the same in every process.
const std::string kCase =
    "--no-plots --set domain.size=[8.0,8.0,8.0] --set grid.cells=[24,24,24] --set capsule[0].level=2 "
    "--set solver.fft_planning=\\\"estimate\\\" --set checkpoint.every=24 ";

class MpiRun : public ::testing::Test {
 protected:
  capsflow_tests::ScratchDir scratch{"capsflow_mpi"};
  const fs::path dir = scratch.path;
};

}  // namespace

// With fluid snapshots of the whole box every 24 steps, gathered on rank 0 from the slabs.
TEST_F(MpiRun, ThreeRanksWriteTheRunOfOneProcessBitwise) {
  const std::string fields = "--set output.fields_every=24 --set output.fields=\\\"volume\\\" ";
  const Result one = alone("run --out " + (dir / "one").string() + " " + kCase + fields + "--set time.t_end=1.0");
  ASSERT_EQ(one.code, 0) << one.output;
  const Result three = on_ranks(3, "run --out " + (dir / "three").string() + " " + kCase + fields + "--set time.t_end=1.0");
  ASSERT_EQ(three.code, 0) << three.output;
  for (const char* f : {"capsules.csv", "fluid.csv", "checkpoint/step_000000048.h5", "fields/step_000024.h5",
                        "fields/step_000048.h5", "fields.xdmf"})
    EXPECT_EQ(read(dir / "one" / f), read(dir / "three" / f)) << f << " differs";
  ASSERT_TRUE(fs::exists(dir / "three" / "fields" / "step_000048.h5"));
  const std::string log = read(dir / "three" / "log.txt");
  EXPECT_NE(log.find("MPI: 3 ranks x 1 OpenMP threads"), std::string::npos) << log;
  EXPECT_NE(log.find("MPI communication on rank 0"), std::string::npos) << log;
}

// Every rank writes its own levels of the checkpoints and fluid snapshots into one file each
// (parallel HDF5): with 12 levels on 5 ranks (blocks of 3) the last rank holds none and still joins
// every collective write; the shear-plane snapshots, the checkpoint and the XDMF series are byte for
// byte those of one process.
TEST_F(MpiRun, ARankWithoutLevelsJoinsTheSharedFilesOfOneProcess) {
  const std::string thin = kCase + "--set grid.cells=[24,12,24] --set output.fields_every=24 --set output.fields=\\\"shear_plane\\\" "
                           "--set time.t_end=0.5 ";
  const Result one = alone("run --out " + (dir / "one").string() + " " + thin);
  ASSERT_EQ(one.code, 0) << one.output;
  const Result five = on_ranks(5, "run --out " + (dir / "five").string() + " " + thin);
  ASSERT_EQ(five.code, 0) << five.output;
  EXPECT_NE(read(dir / "five" / "log.txt").find("slabs of 3 y-levels"), std::string::npos);
  for (const char* f : {"capsules.csv", "checkpoint/step_000000024.h5", "fields/step_000000.h5", "fields/step_000024.h5",
                        "fields.xdmf"}) {
    ASSERT_TRUE(fs::exists(dir / "five" / f)) << f;
    EXPECT_EQ(read(dir / "one" / f), read(dir / "five" / f)) << f << " differs";
  }
}

// A capsule with a viscosity contrast (Fig. 8's lambda = 2 at Re = 0.01) on 3 ranks: the run's
// files are one process's, the fluid snapshots' viscosity included (mu sampled on each rank's
// levels), the log reports the GMRES iterations, and a checkpoint of 3 ranks resumes on 2.
TEST_F(MpiRun, AViscosityContrastOnThreeRanksIsTheRunOfOneProcess) {
  const std::string args = kCase + "--set capsule[0].viscosity_ratio=2.0 --set flow.Re=0.01 --set time.t_end=0.5 " +
                           "--set output.fields_every=6 --set output.fields=\\\"volume\\\" --out ";
  const Result one = alone("run " + args + (dir / "one").string());
  ASSERT_EQ(one.code, 0) << one.output;
  const Result three = on_ranks(3, "run " + args + (dir / "three").string());
  ASSERT_EQ(three.code, 0) << three.output;
  for (const char* f : {"capsules.csv", "fluid.csv", "fields/step_000006.h5"}) {
    ASSERT_TRUE(fs::exists(dir / "three" / f)) << f;
    EXPECT_EQ(read(dir / "one" / f), read(dir / "three" / f)) << f << " differs";
  }
  EXPECT_NE(read(dir / "three" / "log.txt").find("GMRES"), std::string::npos);
  // Stopped half-way on 3 ranks and resumed on 2: the run that never stopped.
  const std::string halfway = std::string(args).replace(args.find("time.t_end=0.5"), 14, "time.t_end=0.25");
  ASSERT_EQ(on_ranks(3, "run " + halfway + (dir / "parts").string()).code, 0);
  const Result rest = on_ranks(2, "resume " + (dir / "parts").string() + " --no-plots --set time.t_end=0.5");
  ASSERT_EQ(rest.code, 0) << rest.output;
  for (const char* f : {"capsules.csv", "fluid.csv"}) EXPECT_EQ(read(dir / "one" / f), read(dir / "parts" / f)) << f;
}

// The shipped small suspension (6 red cells, Navier-Stokes at Re = 0.001, repulsion, separation,
// volume correction) on 2 ranks.
TEST_F(MpiRun, TheSmallSuspensionOnTwoRanksIsTheRunOfOneProcess) {
  const std::string args = std::string(CAPSFLOW_SOURCE_DIR) + "/examples/suspension_small.toml --no-plots " +
                           "--set solver.fft_planning=\\\"estimate\\\" --set time.t_end=2.0 --out ";
  const Result one = alone("run " + args + (dir / "one").string());
  ASSERT_EQ(one.code, 0) << one.output;
  const Result two = on_ranks(2, "run " + args + (dir / "two").string());
  ASSERT_EQ(two.code, 0) << two.output;
  for (const char* f : {"capsules.csv", "fluid.csv", "contacts.csv"})
    EXPECT_EQ(read(dir / "one" / f), read(dir / "two" / f)) << f << " differs";
}

TEST_F(MpiRun, ARunOfOneProcessResumesOnTwoRanksAsIfNeverStopped) {
  const Result straight = alone("run --out " + (dir / "straight").string() + " " + kCase + "--set time.t_end=1.0");
  ASSERT_EQ(straight.code, 0) << straight.output;
  const Result half = alone("run --out " + (dir / "parts").string() + " " + kCase + "--set time.t_end=0.5");
  ASSERT_EQ(half.code, 0) << half.output;
  const Result rest = on_ranks(2, "resume " + (dir / "parts").string() + " --no-plots --set time.t_end=1.0");
  ASSERT_EQ(rest.code, 0) << rest.output;
  EXPECT_EQ(read(dir / "straight" / "capsules.csv"), read(dir / "parts" / "capsules.csv"));
  EXPECT_EQ(read(dir / "straight" / "fluid.csv"), read(dir / "parts" / "fluid.csv"));
}

// A checkpoint written on 3 ranks resumes on 2 as the run that never stopped, in Stokes flow and in
// Navier-Stokes flow (the advection history scattered to its owners).
TEST_F(MpiRun, ACheckpointOfThreeRanksResumesOnTwo) {
  for (const std::string re : {"0.0", "0.001"}) {
    SCOPED_TRACE("flow.Re = " + re);
    const std::string flow = kCase + "--set flow.Re=" + re + " ";
    const fs::path straight = dir / ("straight" + re), parts = dir / ("parts" + re);
    const Result whole = alone("run --out " + straight.string() + " " + flow + "--set time.t_end=1.0");
    ASSERT_EQ(whole.code, 0) << whole.output;
    const Result half = on_ranks(3, "run --out " + parts.string() + " " + flow + "--set time.t_end=0.5");
    ASSERT_EQ(half.code, 0) << half.output;
    const Result rest = on_ranks(2, "resume " + parts.string() + " --no-plots --set time.t_end=1.0");
    ASSERT_EQ(rest.code, 0) << rest.output;
    EXPECT_EQ(read(straight / "capsules.csv"), read(parts / "capsules.csv"));
    EXPECT_EQ(read(straight / "fluid.csv"), read(parts / "fluid.csv"));
  }
}

// A checkpoint that cannot be written (the test hook fails rank 0's write as a full disk would,
// loudly, or silently: a quarter of the file zeroed, which only the ranks' read-back finds) stops
// every rank with the write error's exit code, the older checkpoint kept, and the run resumes from
// it. A rank left waiting in a collective call would hang: the time limit.
TEST_F(MpiRun, ACheckpointThatCannotBeWrittenStopsEveryRankAndKeepsTheOlderOne) {
  for (const std::string how : {"", ":silent"}) {
    SCOPED_TRACE("CAPSFLOW_FAIL_WRITE=checkpoint/step_:2" + how);
    const fs::path run = dir / ("failed" + how.substr(how.empty() ? 0 : 1));
    const Result failed = shell("env CAPSFLOW_FAIL_WRITE=checkpoint/step_:2" + how + " OMPI_ALLOW_RUN_AS_ROOT=1 "
                                "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl_vader_single_copy_mechanism=none OMP_NUM_THREADS=1 "
                                "timeout 240 " MPIEXEC " -np 3 --oversubscribe " CAPSFLOW_EXE " run --out " + run.string() + " " +
                                kCase + "--set time.t_end=1.0");
    EXPECT_EQ(failed.code, 6) << failed.output;
    EXPECT_NE(failed.output.find("step_000000048.h5"), std::string::npos) << failed.output;
    EXPECT_TRUE(fs::exists(run / "checkpoint/step_000000024.h5"));
    EXPECT_FALSE(fs::exists(run / "checkpoint/step_000000048.h5"));
    std::size_t others = 0;  // no temporary file left behind
    for (const auto& e : fs::directory_iterator(run / "checkpoint")) others += e.path().filename() != "step_000000024.h5";
    EXPECT_EQ(others, 0u);
    const Result rest = on_ranks(2, "resume " + run.string() + " --no-plots");
    EXPECT_EQ(rest.code, 0) << rest.output;
  }
}

TEST_F(MpiRun, WhatRanksCannotDoIsRefusedBeforeARunDirectoryExists) {
  const Result thin = on_ranks(9, "run --out " + (dir / "thin").string() + " " + kCase + "--set grid.cells=[24,8,24]");
  EXPECT_EQ(thin.code, 2) << thin.output;
  EXPECT_NE(thin.output.find("cannot be split into 9 slabs"), std::string::npos) << thin.output;
  EXPECT_FALSE(fs::exists(dir / "thin"));
  const Result info = on_ranks(2, "info");
  EXPECT_EQ(info.code, 5) << info.output;
  EXPECT_NE(info.output.find("only run and resume are split over ranks"), std::string::npos) << info.output;
  // One rank under mpirun is a run of one process.
  const Result single = on_ranks(1, "info");
  EXPECT_EQ(single.code, 0) << single.output;
}
