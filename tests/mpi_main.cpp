// main() of the test binaries that run under mpirun: MPI for the whole run (core/mpi_session.hpp),
// the results printed by rank 0, and the failures of the other ranks with their rank (every rank
// runs every test; a failure on any rank fails its process and so mpirun's exit status).
#include <gtest/gtest.h>

#include <cstdio>

#include "capsflow/core/mpi_session.hpp"

namespace {

class FailuresOfThisRank : public ::testing::EmptyTestEventListener {
 public:
  explicit FailuresOfThisRank(int rank) : rank_(rank) {}
  void OnTestPartResult(const ::testing::TestPartResult& r) override {
    if (!r.failed()) return;
    std::fprintf(stderr, "[rank %d] %s:%d: Failure\n%s\n", rank_, r.file_name() ? r.file_name() : "?", r.line_number(),
                 r.summary());
  }

 private:
  int rank_;
};

}  // namespace

int main(int argc, char** argv) {
  capsflow::MpiSession mpi(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  const int rank = capsflow::mpi_rank(MPI_COMM_WORLD);
  if (rank != 0) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
    listeners.Append(new FailuresOfThisRank(rank));
  }
  return RUN_ALL_TESTS();
}
