#include "launcher.hpp"

#include <cstdlib>
#include <string>

#include "capsflow/core/error.hpp"

namespace capsflow::app {
namespace {

int positive_or_one(const char* text) {
  if (text == nullptr) return 1;
  char* end = nullptr;
  const long n = std::strtol(text, &end, 10);
  return (end != text && *end == '\0' && n > 1 && n < 1000000000L) ? static_cast<int>(n) : 1;
}

}  // namespace

int ranks_from_launcher() {
  const int open_mpi = positive_or_one(std::getenv("OMPI_COMM_WORLD_SIZE"));
  return open_mpi > 1 ? open_mpi : positive_or_one(std::getenv("PMI_SIZE"));
}

void refuse_several_ranks() {
  const int ranks = ranks_from_launcher();
  if (ranks <= 1) return;
  throw UnsupportedError("started on " + std::to_string(ranks) +
                         " MPI ranks, but capsflow does not yet split a case over ranks (each rank would run the "
                         "whole case into the same run directory); run it without mpirun, or with -np 1, and use "
                         "--threads for the cores of one machine");
}

}  // namespace capsflow::app
