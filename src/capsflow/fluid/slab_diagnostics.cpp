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

SlabFlowRate::SlabFlowRate(const Grid& g, const Slab& s, MPI_Comm comm)
    : grid_(g), nj_(s.nj), comm_(comm), mine_(static_cast<std::size_t>(s.nj)), all_(static_cast<std::size_t>(g.ny)) {
  const int ranks = mpi_size(comm);
  counts_.resize(static_cast<std::size_t>(ranks));
  offsets_.assign(static_cast<std::size_t>(ranks), 0);
  for (int q = 0; q < ranks; ++q) {
    const ItemRange l = s.levels_of(g, q);
    counts_[q] = static_cast<int>(l.end - l.begin);
    offsets_[q] = static_cast<int>(l.begin);
  }
}

double SlabFlowRate::of(const StaggeredVector& u) const {
  const std::size_t plane = grid_.plane();
  for (int j = 0; j < nj_; ++j) {  // as flow_rate: each level's sum in plane order
    const double* p = u.x.data() + static_cast<std::size_t>(j) * plane;
    double t = 0;
    for (std::size_t q = 0; q < plane; ++q) t += p[q];
    mine_[static_cast<std::size_t>(j)] = t;
  }
  mpi_check(MPI_Allgatherv(mine_.data(), nj_, MPI_DOUBLE, all_.data(), counts_.data(), offsets_.data(), MPI_DOUBLE, comm_),
            "MPI_Allgatherv (flow rate)");
  double sum = 0;
  for (double t : all_) sum += t;
  return sum / static_cast<double>(plane) * grid_.hy;
}

}  // namespace capsflow::fluid
