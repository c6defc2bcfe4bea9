#pragma once
// Errors agreed by the ranks of a communicator (issue #16): a collective stage that fails on one
// rank (a file it cannot write, a part that does not read) must fail on every rank, or the others
// would wait for it in the next collective call. Each rank runs the stage; then the ranks learn
// whether any failed, and every rank throws the capsflow Error of the lowest failing rank, with its
// category and message (a WriteError keeps its file).
#include <mpi.h>

#include <exception>

#include "capsflow/core/error.hpp"

namespace capsflow {

// Collective unless `comm` is MPI_COMM_NULL (then: rethrows `mine`, if any). Only capsflow Errors
// are agreed; `mine` holding anything else is rethrown on this rank alone.
void rethrow_agreed(MPI_Comm comm, std::exception_ptr mine);

template <class Stage>
void on_every_rank(MPI_Comm comm, Stage&& stage) {
  std::exception_ptr mine;
  try {
    stage();
  } catch (const Error&) {
    mine = std::current_exception();
  }
  rethrow_agreed(comm, mine);
}

}  // namespace capsflow
