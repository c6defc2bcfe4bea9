#include "capsflow/fluid/slab_diagnostics.hpp"

#include <algorithm>
#include <vector>

#include "capsflow/core/mpi_session.hpp"
#include "capsflow/fluid/operators.hpp"

namespace capsflow::fluid {
namespace {

// Per level of this rank's first `levels` levels of a, the plane's sum of f(value) in storage
// order (diagnostics.cpp sums a level the same way).
template <class F>
std::vector<double> own_level_sums(const Grid& g, const RealArray& a, int levels, F f) {
  std::vector<double> s(static_cast<std::size_t>(levels), 0.0);
  for (int l = 0; l < levels; ++l) {
    const double* p = a.data() + static_cast<std::size_t>(l) * g.plane();
    double t = 0;
    for (std::size_t q = 0; q < g.plane(); ++q) t += f(p[q]);
    s[static_cast<std::size_t>(l)] = t;
  }
  return s;
}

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

double total(const std::vector<double>& s) {
  double t = 0;
  for (double v : s) t += v;
  return t;
}

}  // namespace

FluidDiagnostics diagnose_slabs(const Grid& g, const Slab& s, MPI_Comm comm, const FlowField& f, const BaseFlow& base,
                                double t) {
  auto sq = [](double v) { return v * v; };
  auto same = [](double v) { return v; };
  // y-faces: each rank its own faces, the top wall's with the rank whose cells reach it.
  const int own_faces = s.nj + (s.nj > 0 && s.holds_top_wall(g) ? 1 : 0);
  const std::vector<double> ux = gathered(own_level_sums(g, f.u.x, s.nj, same), comm);
  const std::vector<double> ux2 = gathered(own_level_sums(g, f.u.x, s.nj, sq), comm);
  const std::vector<double> uy2 = gathered(own_level_sums(g, f.u.y, own_faces, sq), comm);
  const std::vector<double> uz2 = gathered(own_level_sums(g, f.u.z, s.nj, sq), comm);
  const double plane = static_cast<double>(g.plane());
  FluidDiagnostics d;
  d.t = t;
  d.kinetic_energy = 0.5 * (total(ux2) + total(uy2) + total(uz2)) * g.hx * g.hy * g.hz;
  d.wall_shear_top = 1.0 * 2 * (base.u_top(g.ly) - ux.back() / plane) / g.hy;
  d.wall_shear_bottom = 1.0 * 2 * (ux.front() / plane - base.u_bottom(g.ly)) / g.hy;
  d.flow_rate = total(ux) / plane * g.hy;
  double div = s.nj > 0 ? max_abs_divergence(slab_levels_grid(g, s), f.u) : 0.0;
  mpi_check(MPI_Allreduce(MPI_IN_PLACE, &div, 1, MPI_DOUBLE, MPI_MAX, comm), "MPI_Allreduce (diagnostics)");
  d.max_divergence = div;
  d.pressure_gradient = base.drive;
  return d;
}

}  // namespace capsflow::fluid
