#include "capsflow/sim/followers.hpp"

#include <omp.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <stdexcept>
#include <exception>
#include <iostream>
#include <optional>
#include <vector>

#include "capsflow/config/config.hpp"
#include "capsflow/config/loader.hpp"
#include "capsflow/core/error.hpp"
#include "capsflow/core/mpi_session.hpp"
#include "capsflow/sim/simulation.hpp"

namespace capsflow::sim {

void send_command(MPI_Comm comm, Command c) {
  int code = static_cast<int>(c);
  mpi_check(MPI_Bcast(&code, 1, MPI_INT, 0, comm), "MPI_Bcast (command to the followers)");
}

Command receive_command(MPI_Comm comm) {
  int code = 0;
  mpi_check(MPI_Bcast(&code, 1, MPI_INT, 0, comm), "MPI_Bcast (command from rank 0)");
  return static_cast<Command>(code);
}

namespace {

// MPI_Bcast of n elements of `type` (`bytes` each) in pieces of at most 2^30, so that no count
// overflows MPI's int however large an array grows.
void broadcast_elements(MPI_Comm comm, void* data, long n, MPI_Datatype type, std::size_t bytes, const char* what) {
  constexpr long piece = 1L << 30;
  auto* at = static_cast<char*>(data);
  for (long done = 0; done < n; done += piece) {
    const int count = static_cast<int>(std::min(piece, n - done));
    mpi_check(MPI_Bcast(at + static_cast<std::size_t>(done) * bytes, count, type, 0, comm), what);
  }
}

}  // namespace

void broadcast(MPI_Comm comm, std::string& s) {
  long n = static_cast<long>(s.size());
  mpi_check(MPI_Bcast(&n, 1, MPI_LONG, 0, comm), "MPI_Bcast (text size)");
  s.resize(static_cast<std::size_t>(n));
  broadcast_elements(comm, s.data(), n, MPI_CHAR, 1, "MPI_Bcast (text)");
}

void broadcast(MPI_Comm comm, io::Checkpoint& c) {
  broadcast(comm, c.fingerprint);
  long count = static_cast<long>(c.arrays.size());
  double head[2] = {static_cast<double>(c.step), c.t};
  mpi_check(MPI_Bcast(head, 2, MPI_DOUBLE, 0, comm), "MPI_Bcast (checkpoint step)");
  mpi_check(MPI_Bcast(&count, 1, MPI_LONG, 0, comm), "MPI_Bcast (checkpoint arrays)");
  c.step = static_cast<long>(head[0]);
  c.t = head[1];
  c.arrays.resize(static_cast<std::size_t>(count));
  for (auto& [name, values] : c.arrays) {
    broadcast(comm, name);
    long n = static_cast<long>(values.size());
    mpi_check(MPI_Bcast(&n, 1, MPI_LONG, 0, comm), "MPI_Bcast (checkpoint array size)");
    values.resize(static_cast<std::size_t>(n));
    broadcast_elements(comm, values.data(), n, MPI_DOUBLE, sizeof(double), "MPI_Bcast (checkpoint array)");
  }
}

bool agree(MPI_Comm comm, bool ok) {
  int mine = ok ? 1 : 0, all = 0;
  mpi_check(MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MIN, comm), "MPI_Allreduce (agreement)");
  return all == 1;
}

void announce_simulation(MPI_Comm comm, const config::Config& cfg, int threads, std::optional<double> dt) {
  send_command(comm, Command::construct);
  std::string text = cfg.resolved.to_toml(), fingerprint = cfg.resolved.fingerprint();
  broadcast(comm, text);
  broadcast(comm, fingerprint);
  double numbers[3] = {static_cast<double>(threads), dt ? 1.0 : 0.0, dt.value_or(0.0)};
  mpi_check(MPI_Bcast(numbers, 3, MPI_DOUBLE, 0, comm), "MPI_Bcast (simulation set-up)");
  if (!agree(comm, true))
    throw ConfigError("a rank could not rebuild rank 0's configuration from its resolved text (its message is on "
                      "stderr): run from a configuration whose files every rank reads at the same paths");
}

FollowersFinish::~FollowersFinish() {
  try {
    if (mpi_active()) send_command(comm_, Command::finish);
  } catch (...) {  // (a destructor may be running during an exception)
  }
}

namespace {

// An error on this rank alone (MPI, memory): the ranks can no longer keep in step, so the job ends.
[[noreturn]] void abort_job(MPI_Comm comm, const std::exception& e) {
  std::cerr << "capsflow (rank " << mpi_rank(comm) << "): " << e.what() << "; ending every rank\n";
  MPI_Abort(comm, 1);
  std::abort();
}

// One Simulation of rank 0, followed call by call until rank 0 ends it. Returns false when rank 0
// finishes the whole run meanwhile.
bool follow_one(MPI_Comm comm, int& exit_code) {
  std::string text, fingerprint;
  broadcast(comm, text);
  broadcast(comm, fingerprint);
  double numbers[3] = {0, 0, 0};  // threads, has a time step, the time step
  mpi_check(MPI_Bcast(numbers, 3, MPI_DOUBLE, 0, comm), "MPI_Bcast (simulation set-up)");
  std::optional<config::Config> cfg;
  try {
    cfg.emplace(config::build(config::load_string(text, "rank 0's configuration")));
    if (cfg->resolved.fingerprint() != fingerprint)
      throw ConfigError("the configuration reads here with fingerprint " + cfg->resolved.fingerprint() + ", on rank 0 " +
                        fingerprint);
  } catch (const std::exception& e) {
    std::cerr << "capsflow (rank " << mpi_rank(comm) << "): " << e.what() << '\n';
    exit_code = 1;
    cfg.reset();
  }
  if (!agree(comm, cfg.has_value())) return true;  // rank 0 throws the error too
  std::unique_ptr<Simulation> s;
  try {
    const std::optional<double> dt = numbers[1] != 0 ? std::optional<double>(numbers[2]) : std::nullopt;
    omp_set_num_threads(static_cast<int>(numbers[0]));  // as rank 0's --threads (its loops over capsules)
    s = std::make_unique<Simulation>(*cfg, static_cast<int>(numbers[0]), dt, comm);
  } catch (const Error&) {
    // Rank 0 meets the same error in its own construction (same configuration, same checks).
  } catch (const std::exception& e) {
    abort_job(comm, e);
  }
  if (!agree(comm, s != nullptr)) return true;  // the end of the construction, on every rank
  io::Checkpoint spare;
  for (;;) {
    const Command c = receive_command(comm);
    try {
      switch (c) {
        case Command::step: s->step(); break;
        case Command::diagnose: (void)s->fluid_diagnostics(); break;
        case Command::write_fields: s->follow_write_field_snapshot(); break;
        case Command::save_checkpoint: (void)s->save_state(""); break;
        case Command::save_spare: s->save_state_into(spare, ""); break;
        case Command::write_checkpoint: s->follow_write_checkpoint(); break;
        case Command::restore_latest: (void)s->follow_restore_latest(); break;
        case Command::restore: {
          io::Checkpoint received;
          broadcast(comm, received);
          s->slab()->share_fields(nullptr, received);
          s->restore_state(received);
          break;
        }
        case Command::retry: (void)s->retry_finer(spare); break;
        case Command::end: return true;
        case Command::finish: return false;  // rank 0 ended without ending this Simulation (an error)
        default: throw std::runtime_error("unexpected command " + std::to_string(static_cast<int>(c)) + " from rank 0");
      }
    } catch (const NumericalError&) {
      // An unstable step, the same on rank 0 (the same bits): it decides what follows.
    } catch (const IoError&) {
      // A checkpoint that does not fit or does not read, found on every rank at once (the errors of
      // the shared file's reading are agreed by the ranks): rank 0 reports it.
    } catch (const WriteError&) {
      // A checkpoint that could not be written, thrown on every rank alike: rank 0 decides.
    } catch (const std::exception& e) {
      abort_job(comm, e);
    }
  }
}

}  // namespace

int follow_rank_zero(MPI_Comm comm) {
  // Stop signals are rank 0's (mpirun passes them to every rank): a follower that ended on one
  // would leave rank 0 alone in the checkpoint that the signal asks for.
  std::signal(SIGINT, SIG_IGN);
  std::signal(SIGTERM, SIG_IGN);
  int exit_code = 0;
  for (;;) {
    const Command c = receive_command(comm);
    if (c == Command::finish) return exit_code;
    if (c == Command::construct && !follow_one(comm, exit_code)) return exit_code;
  }
}

}  // namespace capsflow::sim
