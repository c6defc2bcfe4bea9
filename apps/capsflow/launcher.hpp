#pragma once
// What the MPI launcher (mpirun, srun) says about this process, read from its environment before
// MPI is initialised (initialising costs about 0.4 s here, for every command).
//
// `capsflow run` does not split a case over ranks yet (issue #16: the fluid's slab solver exists,
// src/capsflow/fluid/slab_stokes.hpp; the capsules' ownership and the shared files do not). Started
// on P > 1 ranks, P copies of the same run would write the same run directory, so every command
// refuses to start there, with the reason.
namespace capsflow::app {

// Ranks the launcher started (OpenMPI's OMPI_COMM_WORLD_SIZE, else PMI_SIZE of MPICH and Slurm);
// 1 when the process was not started by a launcher.
int ranks_from_launcher();

// Throws UnsupportedError naming the rank count when it is more than 1.
void refuse_several_ranks();

}  // namespace capsflow::app
