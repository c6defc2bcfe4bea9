#pragma once
// MPI for the whole process, and the few facts of a communicator the solvers ask for.
//
// capsflow runs as one or more ranks (`mpirun -np P capsflow run ...`), each with its OpenMP
// threads. MPI is initialised once, by an MpiSession in main, with MPI_THREAD_FUNNELED: only the
// master thread of a rank calls MPI (the fluid's transposes and halo exchanges run on it, between
// or inside its parallel regions), never the other threads. A process started without mpirun is a
// run of one rank (OpenMPI's singleton start), so plain `capsflow run` works as it always has.
#include <mpi.h>

namespace capsflow {

class MpiSession {
 public:
  // Initialises MPI unless it already is (then this session leaves finalising to its owner).
  // Throws Error if the library cannot give MPI_THREAD_FUNNELED.
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

 private:
  bool owns_ = false;
};

// True between MPI_Init and MPI_Finalize.
bool mpi_active();
int mpi_rank(MPI_Comm comm);
int mpi_size(MPI_Comm comm);
// Throws Error naming the call and MPI's message when rc is not MPI_SUCCESS.
void mpi_check(int rc, const char* call);

}  // namespace capsflow
