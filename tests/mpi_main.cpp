// main() of the test binaries that run under mpirun: MPI for the whole run (core/mpi_session.hpp),
// the results printed by rank 0 only (every rank runs every test; a failure on any rank fails its
// process and so mpirun's exit status).
#include <gtest/gtest.h>

#include "capsflow/core/mpi_session.hpp"

int main(int argc, char** argv) {
  capsflow::MpiSession mpi(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  if (capsflow::mpi_rank(MPI_COMM_WORLD) != 0) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  return RUN_ALL_TESTS();
}
