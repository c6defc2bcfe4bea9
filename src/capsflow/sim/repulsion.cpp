#include "capsflow/sim/repulsion.hpp"

#include <algorithm>
#include <cmath>

#include "capsflow/mesh/vertex_measures.hpp"

namespace capsflow::sim {

double repulsion_traction(double strength, double range, double d) {
  if (d >= range) return 0.0;
  if (d <= 0.0) return strength;
  const double s = 1.0 - d / range;
  return strength * s * s;
}

RepulsionRanges repulsion_ranges(const config::RepulsionConfig& cfg, double h) {
  const double range = cfg.range.value_or(2.0 * h);
  return {range, cfg.wall_range.value_or(range)};
}

Repulsion::Repulsion(const config::RepulsionConfig& cfg, double h, double Lx, double Ly, double Lz, double wall_layer)
    : strength_(cfg.strength),
      range_(repulsion_ranges(cfg, h).range),
      wall_range_(repulsion_ranges(cfg, h).wall_range),
      Lx_(Lx),
      Lz_(Lz),
      wall_edge_(0.5 * Ly - wall_layer) {}

void Repulsion::find_neighbours(const std::vector<Capsule>& capsules, const CapsuleOwners& owners) {
  const int n = static_cast<int>(capsules.size());
  for (int a = 0; a < n; ++a) {
    neighbours_[a].clear();  // keeps its capacity
    if (n < 2 || !owners.mine(a)) continue;
    for (int b = 0; b < n; ++b)
      if (b != a && (owners.mine(b) || wanted_[b]))  // (another rank's unwanted capsule has stale samples)
        for_each_close_image(lo_[a], hi_[a], samples_[b].lo, samples_[b].hi, Lx_, Lz_, range_,
                             [&](const Vec3& shift) { neighbours_[a].push_back({b, shift}); });
  }
}

// On slabs: the samples of the other ranks' capsules that may neighbour one of this rank's. The
// limit surface lies in its control points' hull, so a capsule whose control-point box is farther
// than range from every owned one's cannot be a neighbour (find_neighbours tests the samples' box,
// which lies inside): the neighbour lists are those of one process.
void Repulsion::sample_neighbours_of_owned(const std::vector<Capsule>& capsules, const CapsuleOwners& owners) {
  const int n = static_cast<int>(capsules.size());
  const double padded = range_ * (1.0 + 1e-9) + 1e-12 * std::max({Lx_, Lz_, 1.0});  // more wanted costs only samples
  for (int b = 0; b < n; ++b) {
    wanted_[b] = 0;
    if (owners.mine(b)) continue;
    for (int a = 0; a < n && !wanted_[b]; ++a)
      if (owners.mine(a))  // (padded: the samples' box may stand out of the hull's by rounding)
        for_each_close_image(lo_[a], hi_[a], lo_[b], hi_[b], Lx_, Lz_, padded, [&](const Vec3&) { wanted_[b] = 1; });
  }
#pragma omp parallel for schedule(dynamic)
  for (int b = 0; b < n; ++b)
    if (wanted_[b]) samples_[b].assign_control(*capsules[b].stencils, capsules[b].x);
}

// F_p += A_p P(d) n_q against every neighbour (sim/repulsion.hpp); returns the total |push|.
double Repulsion::push_from_capsules(Capsule& cap, int a) {
  double total = 0;
  for (const Neighbour& nb : neighbours_[a]) {
    const SurfaceSamples& s = samples_[nb.b];
    const double reach = range_ + s.bin;  // the nearest sample may lie up to a bin beside the foot of p
    for (std::size_t i = 0; i < cap.x.size(); ++i) {
      double d = 0;
      const int q = s.tangent_gap(cap.x[i] - nb.shift, range_, reach, d);  // in b's unshifted frame
      if (q < 0) continue;
      const double traction = repulsion_traction(strength_, range_, d);
      if (traction == 0.0) continue;
      const Vec3 push = (area_[a][i] * traction) * s.n[q];
      cap.F[i] += push;
      total += norm(push);
      ++pushed_of_[a];
    }
  }
  return total;
}

double Repulsion::push_from_walls(Capsule& cap, int a) {
  if (std::max(-lo_[a].y, hi_[a].y) <= wall_edge_ - wall_range_) return 0.0;
  double total = 0;
  for (std::size_t i = 0; i < cap.x.size(); ++i) {
    const double y = cap.x[i].y;
    const double traction = repulsion_traction(strength_, wall_range_, wall_edge_ - std::abs(y));
    if (traction == 0.0) continue;
    const double push = area_[a][i] * traction;
    cap.F[i].y += y > 0 ? -push : push;
    total += push;
    ++pushed_of_[a];
  }
  return total;
}

void Repulsion::add(std::vector<Capsule>& capsules, const CapsuleOwners& owners) {
  const int n = static_cast<int>(capsules.size());
  if (!active() || n == 0) return;
  if (static_cast<int>(samples_.size()) != n) {  // first call: size everything once
    samples_.resize(n);
    lo_.resize(n);
    hi_.resize(n);
    neighbours_.resize(n);
    for (auto& list : neighbours_) list.reserve(neighbour_list_capacity(n));
    area_.resize(n);
    force_on_.resize(n);
    pushed_of_.resize(n);
    wanted_.resize(n);
  }
#pragma omp parallel for schedule(dynamic) if (n > 1)
  for (int a = 0; a < n; ++a) {
    const Capsule& cap = capsules[a];
    lo_[a] = hi_[a] = cap.x[0];
    for (const auto& p : cap.x)
      for (int d = 0; d < 3; ++d) {
        lo_[a][d] = std::min(lo_[a][d], p[d]);
        hi_[a][d] = std::max(hi_[a][d], p[d]);
      }
    if (!owners.mine(a)) continue;  // its owner pushes it
    if (n > 1) samples_[a].assign(*cap.stencils, cap.forces->jets());  // a lone capsule only meets the walls
    mesh::vertex_areas(cap.mesh.faces, cap.x, area_[a]);  // A_p: a third of each control triangle at p [a^2]
  }
  if (n > 1 && owners.distributed()) sample_neighbours_of_owned(capsules, owners);
  find_neighbours(capsules, owners);
#pragma omp parallel for schedule(dynamic) if (n > 1)
  for (int a = 0; a < n; ++a) {
    pushed_of_[a] = 0;
    force_on_[a] = owners.mine(a) ? push_from_capsules(capsules[a], a) + push_from_walls(capsules[a], a) : 0.0;
  }
  pushed_ = 0;
  for (long k : pushed_of_) pushed_ += k;
  if (!owners.distributed()) return;
  owners.share([](std::size_t) -> std::vector<Vec3>* { return nullptr; }, {&force_on_});
  pushed_ = owners.sum(pushed_);
}

}  // namespace capsflow::sim
