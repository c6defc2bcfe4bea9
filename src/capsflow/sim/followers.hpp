#pragma once
// A run on MPI slabs led by rank 0 (issue #16): `mpirun -np P capsflow run case.toml`.
//
// The driver of a run (the run loop, its observers, the run directory and its files, the stop
// signals) runs on rank 0 alone, unchanged. Every call of its sim::Simulation that has collective
// work (the construction, a step, the fluid's diagnostics, a checkpoint, a restore, a retry) first
// sends the other ranks a command (one MPI_Bcast of an int, then what the call needs: the resolved
// configuration, a checkpoint), and they make the same call on their own Simulation: their replica
// of the capsules and their slab of the fluid (sim/slab_coupling.hpp). So every decision (when to
// output, to checkpoint by the clock, to stop on a signal, to give up on an error of an observer) is
// rank 0's, and no rank waits in a collective that rank 0 does not enter. Errors inside a step
// happen on every rank alike (the capsules are the same bits everywhere); the followers leave the
// handling to rank 0, which retries (a command) or ends the Simulation (a command).
#include <mpi.h>

#include <optional>
#include <string>

#include "capsflow/config/config.hpp"
#include "capsflow/io/checkpoint.hpp"

namespace capsflow::sim {

// How the ranks of a Simulation on slabs make its calls.
enum class RankRole {
  in_step,  // every rank makes every call itself (tests; an SPMD driver)
  leader,   // rank 0 makes them and the other ranks follow (follow_rank_zero)
};

enum class Command : int {
  construct = 1,
  step,
  diagnose,
  save_checkpoint,
  save_spare,
  restore,
  retry,
  end,
  finish,
  write_fields,   // every rank writes its levels of a fluid snapshot (Simulation::write_field_snapshot)
  write_checkpoint,  // every rank writes its levels into one shared file (Simulation::write_checkpoint)
  restore_latest,    // every rank reads its levels of the newest intact checkpoint
};

void send_command(MPI_Comm comm, Command c);  // rank 0
Command receive_command(MPI_Comm comm);       // the other ranks
// From rank 0 to all: a string, a checkpoint (its fingerprint, step, time and arrays).
void broadcast(MPI_Comm comm, std::string& s);
void broadcast(MPI_Comm comm, io::Checkpoint& c);

// True on every rank when `ok` is true on every rank (collective).
bool agree(MPI_Comm comm, bool ok);

// On rank 0, first in the construction of a led Simulation: the followers build theirs from this
// configuration (its resolved text, checked by fingerprint), with these threads and time step.
// ConfigError on every rank if one of them cannot.
void announce_simulation(MPI_Comm comm, const config::Config& cfg, int threads, std::optional<double> dt);

// On the ranks other than 0: builds each Simulation rank 0 builds (from its resolved configuration,
// which must give the same fingerprint here) and follows its calls, until rank 0 says finish.
// Returns 0: the run's errors are rank 0's to report (a configuration that differs here is an
// error of this rank, reported on stderr, with exit code 1 after rank 0 finishes).
int follow_rank_zero(MPI_Comm comm);

// On rank 0: tells the followers to finish when it goes out of scope, however main ends.
class FollowersFinish {
 public:
  explicit FollowersFinish(MPI_Comm comm) : comm_(comm) {}
  ~FollowersFinish();
  FollowersFinish(const FollowersFinish&) = delete;
  FollowersFinish& operator=(const FollowersFinish&) = delete;

 private:
  MPI_Comm comm_;
};

}  // namespace capsflow::sim
