// The Stokes solve on MPI slabs (src/capsflow/fluid/slab_stokes.hpp) against the threaded solve
// on one rank (stokes.hpp), on an n^3 grid in the paper's box (10a): ranks x threads chosen by
// the caller, e.g.
//   mpirun -np 2 build/release/bench/slab_bench 128 --threads 1
//   mpirun -np 1 build/release/bench/slab_bench 128 --threads 2
// Prints, on rank 0, milliseconds per solve (median over the solves of the slowest rank), the
// share of that time in the transposes and the halo exchange, and, on one rank, the threaded
// whole-grid solver's time in the same process. Threads wait as `capsflow run`'s do.
#include <mpi.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "capsflow/core/mpi_session.hpp"
#include "capsflow/fluid/slab_stokes.hpp"
#include "capsflow/fluid/stokes.hpp"
#include "wait_policy.hpp"

using namespace capsflow;
using namespace capsflow::fluid;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

template <class Solve>
std::vector<double> time_solves(int solves, Solve&& solve) {
  std::vector<double> ms;
  for (int s = -2; s < solves; ++s) {  // two warm-up solves
    MPI_Barrier(MPI_COMM_WORLD);
    const double start = MPI_Wtime();
    solve();
    double mine = (MPI_Wtime() - start) * 1e3, slowest = 0;
    MPI_Allreduce(&mine, &slowest, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    if (s >= 0) ms.push_back(slowest);
  }
  return ms;
}

}  // namespace

int main(int argc, char** argv) {
  app::wait_passively_unless_told(argv);
  MpiSession mpi(&argc, &argv);
  int n = 64, threads = 1, solves = 20;
  for (int a = 1; a < argc; ++a) {
    const std::string s = argv[a];
    if (s == "--threads" && a + 1 < argc) threads = std::atoi(argv[++a]);
    else if (s == "--solves" && a + 1 < argc) solves = std::atoi(argv[++a]);
    else n = std::atoi(argv[a]);
  }
  const int rank = mpi_rank(MPI_COMM_WORLD), ranks = mpi_size(MPI_COMM_WORLD);
  const Grid g(n, n, n, 10.0, 10.0, 10.0);
  SlabStokesSolver slab_solver(g, {0.0, 1.0}, MPI_COMM_WORLD, threads, Planning::measure);
  const Slab& slab = slab_solver.slab();
  StaggeredVector f = slab_vector(g, slab);
  for (auto* a : {&f.x, &f.y, &f.z})
    for (std::size_t i = 0; i < a->size(); ++i) (*a)[i] = 1e-3 * static_cast<double>((i * 7919 + slab.j0) % 1000);
  FlowField out = slab_flow(g, slab);
  const std::vector<double> ms = time_solves(solves, [&] { slab_solver.solve(f, out); });
  double comm = slab_solver.communication_seconds(), comm_max = 0;
  MPI_Reduce(&comm, &comm_max, 1, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
  if (rank == 0) {
    std::printf("slab_bench %d^3, %d rank(s) x %d thread(s), %d solves (+2 warm-up), slabs of %d levels, %zu modes\n",
                n, ranks, threads, solves, slab.level_block, slab.mode_block);
    std::printf("  slab solver:            %.2f ms per solve (median; min %.2f), transposes + halo %.2f ms per solve "
                "(slowest rank, %.0f %%), %.1f MB on rank 0\n",
                median(ms), *std::min_element(ms.begin(), ms.end()), comm_max * 1e3 / (solves + 2),
                100.0 * comm_max * 1e3 / (solves + 2) / median(ms), slab_solver.memory_bytes() / 1e6);
  }
  if (ranks == 1) {
    StokesSolver whole(g, {0.0, 1.0}, threads, Planning::measure);
    StaggeredVector fw(g);
    for (auto* a : {&fw.x, &fw.y, &fw.z})
      for (std::size_t i = 0; i < a->size(); ++i) (*a)[i] = 1e-3 * static_cast<double>((i * 7919) % 1000);
    FlowField ow(g);
    const std::vector<double> wms = time_solves(solves, [&] { whole.solve(fw, ow); });
    std::printf("  threaded whole solver:  %.2f ms per solve (median; min %.2f), %.1f MB\n", median(wms),
                *std::min_element(wms.begin(), wms.end()), whole.memory_bytes() / 1e6);
  }
  return 0;
}
