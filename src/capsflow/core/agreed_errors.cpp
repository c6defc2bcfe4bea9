#include "capsflow/core/agreed_errors.hpp"

#include <string>
#include <vector>

#include "capsflow/core/mpi_session.hpp"

namespace capsflow {

namespace {

// The error of rank `from`, sent to every rank as its category, its file (a WriteError's) and its
// message (for a WriteError the reason after "cannot write 'FILE': ").
[[noreturn]] void throw_from(MPI_Comm comm, int from, const Error* e) {
  int head[3] = {0, 0, 0};  // category, file length, message length
  std::string file, message;
  if (e != nullptr) {
    message = e->what();
    if (const auto* w = dynamic_cast<const WriteError*>(e)) {
      file = w->file();
      const std::string prefix = "cannot write '" + file + "': ";
      if (message.rfind(prefix, 0) == 0) message = message.substr(prefix.size());
    }
    head[0] = static_cast<int>(e->category());
    head[1] = static_cast<int>(file.size());
    head[2] = static_cast<int>(message.size());
  }
  mpi_check(MPI_Bcast(head, 3, MPI_INT, from, comm), "MPI_Bcast (agreed error)");
  file.resize(static_cast<std::size_t>(head[1]));
  message.resize(static_cast<std::size_t>(head[2]));
  mpi_check(MPI_Bcast(file.data(), head[1], MPI_CHAR, from, comm), "MPI_Bcast (agreed error)");
  mpi_check(MPI_Bcast(message.data(), head[2], MPI_CHAR, from, comm), "MPI_Bcast (agreed error)");
  switch (static_cast<ErrorCategory>(head[0])) {
    case ErrorCategory::config: throw ConfigError(message);
    case ErrorCategory::io: throw IoError(message);
    case ErrorCategory::numerical: throw NumericalError(message);
    case ErrorCategory::unsupported: throw UnsupportedError(message);
    case ErrorCategory::write: throw WriteError(file, message);
  }
  throw Error(static_cast<ErrorCategory>(head[0]), message);
}

}  // namespace

void rethrow_agreed(MPI_Comm comm, std::exception_ptr mine) {
  if (comm == MPI_COMM_NULL) {
    if (mine) std::rethrow_exception(mine);
    return;
  }
  const Error* error = nullptr;
  if (mine) {
    try {
      std::rethrow_exception(mine);
    } catch (const Error& e) {
      error = &e;  // the object `mine` holds, alive as long as `mine`
    } catch (...) {
      std::rethrow_exception(mine);  // not ours to agree
    }
  }
  const int size = mpi_size(comm);
  int first = error != nullptr ? mpi_rank(comm) : size;
  int lowest = size;
  mpi_check(MPI_Allreduce(&first, &lowest, 1, MPI_INT, MPI_MIN, comm), "MPI_Allreduce (agreed error)");
  if (lowest == size) return;
  throw_from(comm, lowest, lowest == mpi_rank(comm) ? error : nullptr);
}

}  // namespace capsflow
