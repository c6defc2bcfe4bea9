#include "capsflow/core/mpi_session.hpp"

#include <string>

#include "capsflow/core/error.hpp"

namespace capsflow {

MpiSession::MpiSession(int* argc, char*** argv) {
  if (mpi_active()) return;
  int provided = MPI_THREAD_SINGLE;
  mpi_check(MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  owns_ = true;
  if (provided < MPI_THREAD_FUNNELED)
    throw Error(ErrorCategory::unsupported,
                "the MPI library gives thread level " + std::to_string(provided) +
                    ", capsflow needs MPI_THREAD_FUNNELED (OpenMP threads inside each rank)");
  // Errors come back as return codes (checked by mpi_check) instead of aborting every rank.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
}

MpiSession::~MpiSession() {
  if (owns_ && mpi_active()) MPI_Finalize();
}

bool mpi_active() {
  int initialised = 0, finalised = 0;
  MPI_Initialized(&initialised);
  MPI_Finalized(&finalised);
  return initialised != 0 && finalised == 0;
}

int mpi_rank(MPI_Comm comm) {
  int r = 0;
  mpi_check(MPI_Comm_rank(comm, &r), "MPI_Comm_rank");
  return r;
}

int mpi_size(MPI_Comm comm) {
  int s = 1;
  mpi_check(MPI_Comm_size(comm, &s), "MPI_Comm_size");
  return s;
}

void mpi_check(int rc, const char* call) {
  if (rc == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(rc, text, &length);
  throw Error(ErrorCategory::numerical, std::string(call) + " failed: " + std::string(text, length));
}

}  // namespace capsflow
