#include "launcher.hpp"

#include <cstdlib>
#include <string>

#include "capsflow/core/error.hpp"
#include "capsflow/core/mpi_session.hpp"
#include "capsflow/sim/followers.hpp"

namespace capsflow::app {
namespace {

int positive_or_one(const char* text) {
  if (text == nullptr) return 1;
  char* end = nullptr;
  const long n = std::strtol(text, &end, 10);
  return (end != text && *end == '\0' && n > 1 && n < 1000000000L) ? static_cast<int>(n) : 1;
}

MPI_Comm& communicator() {
  static MPI_Comm c = MPI_COMM_NULL;
  return c;
}

double& share() {
  static double s = 1.0;
  return s;
}

// Ranks that share this process's memory (MPI_COMM_TYPE_SHARED).
int ranks_on_this_machine() {
  MPI_Comm local = MPI_COMM_NULL;
  mpi_check(MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &local), "MPI_Comm_split_type");
  const int n = mpi_size(local);
  MPI_Comm_free(&local);
  return n;
}

// The subcommand: the first argument that is not an option.
std::string subcommand(int argc, const char* const* argv) {
  for (int a = 1; a < argc; ++a)
    if (argv[a][0] != '-') return argv[a];
  return "";
}

}  // namespace

int ranks_from_launcher() {
  // mpirun of OpenMPI; MPICH's hydra and srun with PMI-2; srun itself (with PMIx, which sets no
  // size of its own, only SLURM_STEP_NUM_TASKS tells; sbatch alone sets no SLURM_STEP_*).
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "SLURM_STEP_NUM_TASKS"})
    if (const int n = positive_or_one(std::getenv(name)); n > 1) return n;
  return 1;
}

MPI_Comm run_communicator() { return communicator(); }

double machine_share() { return share(); }

int run_on_ranks(int argc, const char* const* argv, int (*dispatch)(int, const char* const*)) {
  const MpiSession mpi(nullptr, nullptr);
  const int rank = mpi_rank(MPI_COMM_WORLD), ranks = mpi_size(MPI_COMM_WORLD);
  if (ranks == 1) return dispatch(argc, argv);  // the launcher's variables without its ranks
  const int on_this_machine = ranks_on_this_machine();  // collective: before the ranks part
  if (rank != 0) return sim::follow_rank_zero(MPI_COMM_WORLD);
  const sim::FollowersFinish finish(MPI_COMM_WORLD);  // however rank 0 ends, the followers end too
  const std::string command = subcommand(argc, argv);
  if (command != "run" && command != "resume")
    throw UnsupportedError("capsflow " + (command.empty() ? std::string("(no command)") : command) + " on " +
                           std::to_string(ranks) + " MPI ranks: only run and resume are split over ranks; run it without "
                           "mpirun, or with -np 1");
  communicator() = MPI_COMM_WORLD;
  share() = static_cast<double>(on_this_machine) / ranks;
  const int code = dispatch(argc, argv);
  communicator() = MPI_COMM_NULL;
  share() = 1.0;
  return code;
}

}  // namespace capsflow::app
