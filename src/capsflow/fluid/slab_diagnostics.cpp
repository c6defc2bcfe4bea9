#include "capsflow/fluid/slab_diagnostics.hpp"

#include <vector>

#include "capsflow/core/mpi_session.hpp"
#include "capsflow/fluid/operators.hpp"

namespace capsflow::fluid {
namespace {

// The whole field's per-level sums, every rank's in level order.
std::vector<double> gathered(const std::vector<double>& mine, MPI_Comm comm) {
  const int ranks = mpi_size(comm);
  int count = static_cast<int>(mine.size());
  std::vector<int> counts(ranks), offsets(ranks, 0);
  mpi_check(MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, comm), "MPI_Allgather (diagnostics)");
  for (int q = 1; q < ranks; ++q) offsets[q] = offsets[q - 1] + counts[q - 1];
  std::vector<double> all(static_cast<std::size_t>(offsets.back() + counts.back()));
  mpi_check(MPI_Allgatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE, comm),
            "MPI_Allgatherv (diagnostics)");
  return all;
}

}  // namespace

FluidDiagnostics diagnose_slabs(const Grid& g, const Slab& s, MPI_Comm comm, const FlowField& f, const BaseFlow& base,
                                double t) {
  // y-faces: each rank its own faces, the top wall's with the rank whose cells reach it.
  const int own_faces = s.nj + (s.nj > 0 && s.holds_top_wall(g) ? 1 : 0);
  const LevelSums mine = level_sums(g, f.u, s.nj, own_faces);
  const LevelSums all{gathered(mine.u, comm), gathered(mine.u2, comm), gathered(mine.v2, comm), gathered(mine.w2, comm)};
  double div = s.nj > 0 ? max_abs_divergence(slab_levels_grid(g, s), f.u) : 0.0;
  mpi_check(MPI_Allreduce(MPI_IN_PLACE, &div, 1, MPI_DOUBLE, MPI_MAX, comm), "MPI_Allreduce (diagnostics)");
  return diagnose_from(g, all, div, base, t);
}

}  // namespace capsflow::fluid
