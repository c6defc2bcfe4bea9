// Errors agreed by the ranks (core/agreed_errors.hpp), on 1-4 ranks. Catches: a rank that fails
// alone and leaves the others waiting (a hang: the test's time limit), the wrong rank's error
// reported, a category or a WriteError's file lost on the way, and an agreement that throws when
// no rank failed.
#include "capsflow/core/agreed_errors.hpp"

#include <gtest/gtest.h>
#include <mpi.h>

#include <string>

#include "capsflow/core/mpi_session.hpp"

using namespace capsflow;

TEST(AgreedErrors, NoErrorOnAnyRankThrowsNothing) {
  int calls = 0;
  EXPECT_NO_THROW(on_every_rank(MPI_COMM_WORLD, [&] { ++calls; }));
  EXPECT_EQ(calls, 1);
}

// The last rank and every odd rank fail with their own messages: every rank throws the error of
// the lowest failing rank, with its category.
TEST(AgreedErrors, EveryRankThrowsTheLowestFailingRanksError) {
  const int rank = mpi_rank(MPI_COMM_WORLD), ranks = mpi_size(MPI_COMM_WORLD);
  const bool fails = rank == ranks - 1 || rank % 2 == 1;
  const int lowest = ranks == 1 ? 0 : 1;
  try {
    on_every_rank(MPI_COMM_WORLD, [&] {
      if (fails) throw IoError("part " + std::to_string(rank) + " does not read");
    });
    FAIL() << "rank " << rank << " did not throw";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), "part " + std::to_string(lowest) + " does not read") << "on rank " << rank;
  }
}

TEST(AgreedErrors, AWriteErrorKeepsItsFileAndReason) {
  const int rank = mpi_rank(MPI_COMM_WORLD), ranks = mpi_size(MPI_COMM_WORLD);
  try {
    on_every_rank(MPI_COMM_WORLD, [&] {
      if (rank == ranks - 1) throw WriteError("/run/checkpoint/step_000000010.h5", "disk full");
    });
    FAIL() << "rank " << rank << " did not throw";
  } catch (const WriteError& e) {
    EXPECT_EQ(e.file(), "/run/checkpoint/step_000000010.h5");
    EXPECT_EQ(std::string(e.what()), "cannot write '/run/checkpoint/step_000000010.h5': disk full");
    EXPECT_EQ(e.category(), ErrorCategory::write);
  }
}

// Without a communicator (a run of one process, which starts no MPI): the error as it was.
TEST(AgreedErrors, WithoutACommunicatorTheErrorIsRethrownAsItIs) {
  EXPECT_THROW(on_every_rank(MPI_COMM_NULL, [] { throw NumericalError("unstable"); }), NumericalError);
  EXPECT_NO_THROW(on_every_rank(MPI_COMM_NULL, [] {}));
}
