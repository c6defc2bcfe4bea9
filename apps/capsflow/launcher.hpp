#pragma once
// How capsflow runs under an MPI launcher (mpirun, srun), read from its environment before MPI is
// initialised (initialising costs about 0.4 s here, which a run without mpirun does not pay).
//
// On P > 1 ranks (issue #16), rank 0 runs the command and the others follow it
// (src/capsflow/sim/followers.hpp): `run` and `resume` of capsule cases with the fluid on slabs of
// y-levels (src/capsflow/sim/slab_coupling.hpp says which cases); every other command is refused
// there, with the reason. On one rank, with or without mpirun, capsflow runs as it always has.
#include <mpi.h>

namespace capsflow::app {

// Ranks the launcher started (OpenMPI's OMPI_COMM_WORLD_SIZE, else PMI_SIZE of MPICH and of srun
// with PMI-2, else Slurm's SLURM_STEP_NUM_TASKS of an srun step); 1 when the process was not
// started by a launcher. A process that a launcher's variables reach but MPI gives one rank (a
// child of an MPI program) runs as without mpirun.
int ranks_from_launcher();

// main_cli on P > 1 ranks: MPI initialised, rank 0 dispatches `args` (run or resume only; an
// UnsupportedError for the others), the other ranks follow it. Returns the exit code.
int run_on_ranks(int argc, const char* const* argv, int (*dispatch)(int, const char* const*));

// The communicator a run puts its fluid's slabs on: MPI_COMM_WORLD inside run_on_ranks, else
// MPI_COMM_NULL (the whole grid in this process).
MPI_Comm run_communicator();

// The part of the fluid this machine holds: its ranks (those sharing its memory) over all ranks
// inside run_on_ranks, else 1. For the memory check of a run.
double machine_share();

}  // namespace capsflow::app
