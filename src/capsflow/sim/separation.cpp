#include "capsflow/sim/separation.hpp"

#include <algorithm>
#include <cmath>

namespace capsflow::sim {

SeparationGaps separation_gaps(const config::CorrectionConfig& cfg, double h) {
  const double gap = cfg.min_gap.value_or(0.5 * h);
  return {gap, cfg.wall_gap.value_or(gap)};
}

Separation::Separation(const config::CorrectionConfig& cfg, double h, double Lx, double Ly, double Lz, double wall_layer)
    : min_gap_(separation_gaps(cfg, h).min_gap),
      wall_gap_(separation_gaps(cfg, h).wall_gap),
      sweeps_(cfg.sweeps),
      Lx_(Lx),
      Lz_(Lz),
      wall_edge_(0.5 * Ly - wall_layer) {}

void Separation::size_buffers(const std::vector<Capsule>& capsules) {
  const std::size_t n = capsules.size();
  if (samples_.size() == n) return;
  samples_.resize(n);
  weight_sum_.resize(n);
  dp_.resize(n);
  dx_.resize(n);
  neighbours_.resize(n);
  for (auto& list : neighbours_) list.reserve(neighbour_list_capacity(n));
  stale_.assign(n, 1);
  moving_.assign(n, 0);
  near_.assign(n, 0);
  lo_.resize(n);
  hi_.resize(n);
  smallest_of_.assign(n, 0.0);
  moved_of_.assign(n, 0);
  if (shift_.size() != n) shift_.assign(n, Vec3{});
  for (std::size_t c = 0; c < n; ++c) {
    const auto& s = *capsules[c].stencils;
    weight_sum_[c].assign(capsules[c].x.size(), 0.0);
    for (int p = 0; p < s.point_count(); ++p)
      for (int k = s.begin(p); k < s.end(p); ++k)
        weight_sum_[c][s.vertices()[k]] += std::max(0.0, s.weights()[6 * static_cast<std::size_t>(k)]);
    samples_[c].x.resize(s.point_count());
    samples_[c].n.resize(s.point_count());
    dp_[c].resize(s.point_count());
    dx_[c].resize(capsules[c].x.size());
  }
  // Bin every capsule once, so that a cell sampled for the first time later (when it first comes
  // near another) finds its bins sized and the step does not allocate; stale_ keeps them redone.
  for (std::size_t c = 0; c < n; ++c) sample(capsules[c], static_cast<int>(c));
}

// Positions and outward normals of the limit surface at the quadrature points, then the samples'
// box and bins.
void Separation::sample(const Capsule& cap, int a) { samples_[a].assign_control(*cap.stencils, cap.x); }

// Capsules whose control-point boxes come within min_gap of another's: only their limit surfaces
// can (the limit surface lies in the convex hull of its control points, the weights being
// non-negative and summing to 1), so only they are sampled.
void Separation::find_candidates(const std::vector<Capsule>& capsules) {
  const int n = static_cast<int>(capsules.size());
  for (int a = 0; a < n; ++a) {
    lo_[a] = hi_[a] = capsules[a].x[0];
    for (const auto& p : capsules[a].x)
      for (int d = 0; d < 3; ++d) {
        lo_[a][d] = std::min(lo_[a][d], p[d]);
        hi_[a][d] = std::max(hi_[a][d], p[d]);
      }
  }
  for (int a = 0; a < n; ++a) {
    near_[a] = 0;
    if (min_gap_ <= 0) continue;
    for (int b = 0; b < n && !near_[a]; ++b)
      if (b != a)
        for_each_close_image(lo_[a], hi_[a], lo_[b], hi_[b], Lx_, Lz_, min_gap_, [&](const Vec3&) { near_[a] = 1; });
  }
}

void Separation::find_neighbours(int n, const CapsuleOwners& owners) {
  for (int a = 0; a < n; ++a) {
    neighbours_[a].clear();  // keeps its capacity
    if (!near_[a] || !owners.mine(a)) continue;
    for (int b = 0; b < n; ++b)
      if (b != a && near_[b])
        for_each_close_image(samples_[a].lo, samples_[a].hi, samples_[b].lo, samples_[b].hi, Lx_, Lz_, min_gap_,
                             [&](const Vec3& shift) { neighbours_[a].push_back({b, shift}); });
  }
}

// dx of capsule a for this sweep (sim/separation.hpp); false when nothing is too close.
bool Separation::wanted_displacement(const Capsule& cap, int a) {
  const auto& s = *cap.stencils;
  SurfaceSamples& mine = samples_[a];
  std::vector<Vec3>& dp = dp_[a];
  std::vector<Vec3>& dx = dx_[a];
  bool any = false;
  double smallest = min_gap_;
  if (!neighbours_[a].empty()) {
    std::fill(dp.begin(), dp.end(), Vec3{});
    for (const Neighbour& nb : neighbours_[a]) {
      const SurfaceSamples& other = samples_[nb.b];
      // A point within min_gap of the surface has a sample within min_gap plus the covering radius
      // (about a sample spacing, half a bin): no need to search farther (it is the hot loop).
      const double reach = min_gap_ + 0.5 * other.bin;
      for (std::size_t q = 0; q < mine.x.size(); ++q) {
        double d = 0;
        const int r = other.tangent_gap(mine.x[q] - nb.shift, min_gap_, reach, d);  // in b's unshifted frame
        if (r < 0 || d >= min_gap_) continue;
        dp[q] += (0.5 * (min_gap_ - d)) * other.n[r];
        smallest = std::min(smallest, d);
        any = true;
      }
    }
  }
  smallest_of_[a] = smallest;
  if (any) {
    std::fill(dx.begin(), dx.end(), Vec3{});
    const auto& verts = s.vertices();
    const auto& wts = s.weights();
    for (int p = 0; p < s.point_count(); ++p) {
      if (dp[p].x == 0.0 && dp[p].y == 0.0 && dp[p].z == 0.0) continue;
      for (int k = s.begin(p); k < s.end(p); ++k)
        dx[verts[k]] += std::max(0.0, wts[6 * static_cast<std::size_t>(k)]) * dp[p];
    }
    for (std::size_t i = 0; i < dx.size(); ++i)
      if (weight_sum_[a][i] > 0) dx[i] = dx[i] / weight_sum_[a][i];
  }
  if (wall_gap_ > 0)
    for (std::size_t i = 0; i < cap.x.size(); ++i) {
      const double y = cap.x[i].y, gap = wall_edge_ - std::abs(y);
      if (gap >= wall_gap_) continue;
      if (!any) {
        std::fill(dx.begin(), dx.end(), Vec3{});
        any = true;
      }
      // Straight back to wall_gap, whatever the membrane push asked along y.
      dx[i].y = (y > 0 ? -1.0 : 1.0) * (wall_gap_ - gap);
    }
  return any;
}

void Separation::apply(std::vector<Capsule>& capsules, const CapsuleOwners& owners) {
  const int n = static_cast<int>(capsules.size());
  moved_ = 0;
  sweeps_done_ = 0;
  smallest_gap_ = min_gap_;
  if (!active() || n == 0) return;
  size_buffers(capsules);
  find_candidates(capsules);
  std::copy(near_.begin(), near_.end(), stale_.begin());
  for (int sweep = 0; sweep < sweeps_; ++sweep) {
    // Every rank samples every moved candidate: a neighbour of another rank's capsule may be this
    // rank's (cheaper than sending the samples: 3 of the 6 stencil weights per point).
#pragma omp parallel for schedule(dynamic) if (n > 1)
    for (int a = 0; a < n; ++a)
      if (stale_[a]) sample(capsules[a], a);
    find_neighbours(n, owners);
    bool any = false;
#pragma omp parallel for schedule(dynamic) reduction(|| : any) if (n > 1)
    for (int a = 0; a < n; ++a) {
      smallest_of_[a] = min_gap_;
      moving_[a] = owners.mine(a) && wanted_displacement(capsules[a], a) ? 1 : 0;
      any = any || moving_[a];
    }
    sweeps_done_ = sweep + 1;
    smallest_gap_ = owners.min(*std::min_element(smallest_of_.begin(), smallest_of_.end()));
    if (owners.distributed()) {  // the owners' displacements to every rank
      owners.combine_flags(moving_);
      any = std::find(moving_.begin(), moving_.end(), 1) != moving_.end();
      if (any) owners.share([this](std::size_t a) { return moving_[a] ? &dx_[a] : nullptr; });
    }
    if (!any) break;
#pragma omp parallel for schedule(dynamic) if (n > 1)
    for (int a = 0; a < n; ++a) {
      stale_[a] = moving_[a] && near_[a];
      moved_of_[a] = 0;
      if (!moving_[a]) continue;
      Vec3 sum;
      for (std::size_t i = 0; i < capsules[a].x.size(); ++i) {
        const Vec3& d = dx_[a][i];
        if (d.x == 0.0 && d.y == 0.0 && d.z == 0.0) continue;
        capsules[a].x[i] += d;
        sum += d;
        ++moved_of_[a];
      }
      shift_[a] += sum / static_cast<double>(capsules[a].x.size());
    }
    for (long k : moved_of_) moved_ += k;
  }
}

}  // namespace capsflow::sim
