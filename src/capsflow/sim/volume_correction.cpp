#include "capsflow/sim/volume_correction.hpp"

#include <cmath>

#include "capsflow/sim/capsule_loop.hpp"
#include "capsflow/subdivision/surface_geometry.hpp"

namespace capsflow::sim {

void VolumeCorrection::reserve(const std::vector<Capsule>& capsules) {
  if (!enabled_) return;
  const std::size_t n = capsules.size();
  jets_.resize(n);
  g_.resize(n);
  entries_.resize(n);
  for (std::size_t c = 0; c < n; ++c) {
    capsules[c].stencils->evaluate(capsules[c].x, jets_[c]);  // sizes (and first-touches) the jets
    g_[c].resize(capsules[c].x.size());
    entries_[c].resize(capsules[c].stencils->vertices().size());
  }
  // (apart: a state restored from before the first step has no records yet)
  if (shift_.size() != n) shift_.assign(n, 0.0);
}

void VolumeCorrection::project(std::vector<Capsule>& capsules, const std::vector<double>& initial,
                               const CapsuleOwners& owners) {
  const int n = static_cast<int>(capsules.size());
  if (!enabled_ || n == 0) return;
  if (jets_.size() != capsules.size() || shift_.size() != capsules.size()) reserve(capsules);
  for_each_capsule(n, [&](int c) {
    if (owners.mine(c)) project_one(c, capsules[c], initial[c]);
  });
  owners.share([&](std::size_t c) { return &capsules[c].x; }, {&shift_});
}

// x_I += delta g_I with g = dV/dx at the current control points and delta = (V_0 - V)/|g|^2;
// the record grows by |delta| rms|g|.
void VolumeCorrection::project_one(std::size_t c, Capsule& cap, double initial) {
  if (!enabled_) return;
  if (c >= jets_.size() || c >= shift_.size()) return;  // never sized: reserve() first
  auto& jets = jets_[c];
  auto& g = g_[c];
  const subdivision::SurfaceStencils& s = *cap.stencils;
  // One parallel region (issue #17: the single capsule's correction ran on one thread): the
  // surface, then V and the origin on one thread (a serial sum: the same bits for any thread
  // count), then the gradient gathered per vertex. Inside a loop over capsules the region is an
  // inactive nested one, and all of it runs on the capsule's thread.
  double volume = 0;
  Vec3 origin;
  jets.resize(static_cast<std::size_t>(s.point_count()));
#pragma omp parallel
  {
#pragma omp for schedule(static)
    for (int p = 0; p < s.point_count(); ++p) jets[p] = s.evaluate_point_first(cap.x, p);  // V and dV/dx need no curvature
#pragma omp single
    {
      volume = subdivision::integrate(s, jets).volume;
      origin = subdivision::mean_position(s, jets);
    }
    subdivision::volume_gradient(s, jets, origin, g, entries_[c]);
  }
  double g2 = 0;
  for (const auto& gi : g) g2 += dot(gi, gi);
  const double delta = g2 > 0 ? (initial - volume) / g2 : 0.0;
  for (std::size_t i = 0; i < cap.x.size(); ++i) cap.x[i] += delta * g[i];
  shift_[c] += std::abs(delta) * std::sqrt(g2 / static_cast<double>(g.size()));
}

}  // namespace capsflow::sim
