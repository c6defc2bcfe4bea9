#include "capsflow/sim/contact.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace capsflow::sim {

namespace {

// Per-axis distance of p to the box [lo, hi] (0 inside), squared and summed.
double box_distance2(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  double s = 0;
  for (int d = 0; d < 3; ++d) {
    const double e = std::max({lo[d] - p[d], 0.0, p[d] - hi[d]});
    s += e * e;
  }
  return s;
}

}  // namespace

void SurfaceSamples::assign(const subdivision::SurfaceStencils& stencils, const std::vector<subdivision::SurfaceJet>& jets) {
  const std::size_t n_points = jets.size();
  x.resize(n_points);
  n.resize(n_points);
  double area = 0;
  for (std::size_t p = 0; p < n_points; ++p) {
    const Vec3 m = cross(jets[p].a1, jets[p].a2);  // outward (subdivision/surface_geometry.hpp)
    const double J = norm(m);
    x[p] = jets[p].x;
    n[p] = m / J;
    area += stencils.weight(static_cast<int>(p)) * J;
  }
  bin_samples(area);
}

void SurfaceSamples::assign_control(const subdivision::SurfaceStencils& stencils, const std::vector<Vec3>& control) {
  const int n_points = stencils.point_count();
  x.resize(static_cast<std::size_t>(n_points));
  n.resize(static_cast<std::size_t>(n_points));
  double area = 0;
  for (int p = 0; p < n_points; ++p) {
    const subdivision::SurfaceJet j = stencils.evaluate_point_first(control, p);
    const Vec3 m = cross(j.a1, j.a2);
    const double J = norm(m);
    x[p] = j.x;
    n[p] = m / J;
    area += stencils.weight(p) * J;
  }
  bin_samples(area);
}

void SurfaceSamples::bin_samples(double area) {
  const std::size_t n_points = x.size();
  lo = hi = n_points ? x[0] : Vec3{};
  for (const auto& p : x)
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], p[d]);
      hi[d] = std::max(hi[d], p[d]);
    }
  // Bins of about two sample spacings: a query usually ends after the first ring.
  const double spacing = std::sqrt(area / std::max<std::size_t>(n_points, 1));
  bin = std::max(2.0 * spacing, 1e-12);
  std::size_t total = 1;
  for (int d = 0; d < 3; ++d) {
    nb[d] = std::max(1, static_cast<int>(std::ceil((hi[d] - lo[d]) / bin)) + (hi[d] > lo[d] ? 0 : 1));
    total *= static_cast<std::size_t>(nb[d]);
  }
  // Counting sort of the samples by bin.
  // With room to spare when the box outgrows the bins: a deforming cell's box grows a little now and
  // then, and each growth would otherwise reallocate inside the step.
  if (bin_start.capacity() < total + 1) bin_start.reserve(2 * (total + 1));
  if (scratch_.capacity() < total + 1) scratch_.reserve(2 * (total + 1));
  bin_start.assign(total + 1, 0);
  bin_points.resize(n_points);
  const auto bin_of = [&](const Vec3& p) {
    int k[3];
    for (int d = 0; d < 3; ++d) k[d] = std::clamp(static_cast<int>((p[d] - lo[d]) / bin), 0, nb[d] - 1);
    return (static_cast<std::size_t>(k[0]) * nb[1] + k[1]) * nb[2] + k[2];
  };
  for (const auto& p : x) ++bin_start[bin_of(p) + 1];
  for (std::size_t b = 0; b < total; ++b) bin_start[b + 1] += bin_start[b];
  std::vector<int>& fill = scratch_;
  fill.assign(bin_start.begin(), bin_start.end() - 1);
  for (std::size_t p = 0; p < n_points; ++p) bin_points[fill[bin_of(x[p])]++] = static_cast<int>(p);
}

int SurfaceSamples::nearest(const Vec3& p, double reach, double& dist2) const {
  dist2 = reach * reach;
  int best = -1;
  if (x.empty() || box_distance2(p, lo, hi) > dist2) return -1;
  int k[3];
  for (int d = 0; d < 3; ++d) k[d] = static_cast<int>(std::floor((p[d] - lo[d]) / bin));
  // The samples of bins z0..z1 of one (ix, iy) column lie contiguously in bin_points.
  const auto visit_run = [&](std::size_t column, int z0, int z1) {
    for (int e = bin_start[column + z0]; e < bin_start[column + z1 + 1]; ++e) {
      const int q = bin_points[e];
      const Vec3 r = p - x[q];
      const double d2 = dot(r, r);
      if (d2 < dist2 || (d2 == dist2 && best >= 0 && q < best)) {  // ties: lowest index, for determinism
        dist2 = d2;
        best = q;
      }
    }
  };
  // A bin r rings away is at least (r - 1) bins from p along some axis: beyond the ring where that
  // exceeds the reach nothing is accepted (the hair of 1e-9 covers the round-off of binning p).
  const int r_max = static_cast<int>(std::ceil(reach * (1 + 1e-9) / bin));
  for (int r = 0; r <= r_max; ++r) {
    // Chebyshev ring r around k: bins with max(|i - k|) = r, clipped to the grid.
    const int x0 = std::max(0, k[0] - r), x1 = std::min(nb[0] - 1, k[0] + r);
    const int y0 = std::max(0, k[1] - r), y1 = std::min(nb[1] - 1, k[1] + r);
    const int zr0 = std::max(0, k[2] - r), zr1 = std::min(nb[2] - 1, k[2] + r);
    for (int ix = x0; ix <= x1; ++ix)
      for (int iy = y0; iy <= y1; ++iy) {
        const std::size_t column = (static_cast<std::size_t>(ix) * nb[1] + iy) * nb[2];
        if (std::abs(ix - k[0]) == r || std::abs(iy - k[1]) == r) {
          if (zr0 <= zr1) visit_run(column, zr0, zr1);  // on the ring's faces: the whole z extent, one run
        } else {                        // inside the faces only the ring's two z ends are new
          if (k[2] - r >= 0 && k[2] - r < nb[2]) visit_run(column, k[2] - r, k[2] - r);
          if (r > 0 && k[2] + r >= 0 && k[2] + r < nb[2]) visit_run(column, k[2] + r, k[2] + r);
        }
      }
    // Every bin not yet visited is at least r bins away along some axis.
    const double reached = r * bin;
    if (best >= 0 && dist2 <= reached * reached) break;
  }
  return best;
}

int SurfaceSamples::tangent_gap(const Vec3& p, double range, double reach, double& d) const {
  if (box_distance2(p, lo, hi) > range * range) return -1;
  double d2 = 0;
  const int nearest_sample = nearest(p, reach, d2);
  if (nearest_sample < 0) return -1;
  // The largest tangent-plane distance over the samples around the nearest one: on a convex
  // surface the signed distance of p is the largest (p - q) . n_q over all surface points q,
  // inside and out, and the nearest sample's own plane can be far off where the surface turns
  // within a sample spacing (the rim of a coarse red cell reported overlaps of cells whose
  // control meshes were 0.38 a apart). The foot of p lies within the covering radius (about a
  // sample spacing, half a bin) of a sample, so that sample is within this radius. Where the
  // surface is concave (a red cell's dimple, radius R) the largest plane overestimates the gap
  // by up to radius^2 / (2 R).
  const double radius = std::sqrt(d2) + 0.5 * bin;
  int best = nearest_sample;
  d = dot(p - x[best], n[best]);
  int k0[3], k1[3];
  for (int a = 0; a < 3; ++a) {
    k0[a] = std::max(0, static_cast<int>(std::floor((p[a] - radius - lo[a]) / bin)));
    k1[a] = std::min(nb[a] - 1, static_cast<int>(std::floor((p[a] + radius - lo[a]) / bin)));
  }
  if (k1[2] < k0[2]) return best;  // cannot happen (the nearest sample lies in the box), but guards the run below
  for (int ix = k0[0]; ix <= k1[0]; ++ix)
    for (int iy = k0[1]; iy <= k1[1]; ++iy) {
      // Bins k0[2]..k1[2] of this column: one contiguous run of bin_points.
      const std::size_t column = (static_cast<std::size_t>(ix) * nb[1] + iy) * nb[2];
      for (int e = bin_start[column + k0[2]]; e < bin_start[column + k1[2] + 1]; ++e) {
        const int q = bin_points[e];
        const Vec3 r = p - x[q];
        if (dot(r, r) > radius * radius) continue;
        const double t = dot(r, n[q]);
        if (t > d || (t == d && q < best)) {  // ties: lowest index, for determinism
          d = t;
          best = q;
        }
      }
    }
  return best;
}

double box_distance(const Vec3& lo_a, const Vec3& hi_a, const Vec3& lo_b, const Vec3& hi_b, const Vec3& shift) {
  double s = 0;
  for (int d = 0; d < 3; ++d) {
    const double e = std::max({lo_b[d] + shift[d] - hi_a[d], 0.0, lo_a[d] - hi_b[d] - shift[d]});
    s += e * e;
  }
  return std::sqrt(s);
}

bool pair_gap(const SurfaceSamples& a, const SurfaceSamples& b, const Vec3& shift, double range, double& gap,
              Vec3& where) {
  bool found = false;
  gap = range;
  // Samples of `from` (displaced by `offset`) against the surface `to`.
  const auto sweep = [&](const SurfaceSamples& from, const Vec3& offset, const SurfaceSamples& to) {
    for (std::size_t i = 0; i < from.x.size(); ++i) {
      double d = 0;
      if (to.tangent_gap(from.x[i] + offset, range, range, d) < 0) continue;
      if (d < gap) {
        gap = d;
        where = from.x[i];
        found = true;
      }
    }
  };
  sweep(a, -1.0 * shift, b);  // a in b's frame
  sweep(b, shift, a);         // the image of b in a's frame
  return found;
}

const std::vector<ContactPair>& ContactFinder::measure(const std::vector<Capsule>& capsules) {
  const int n = static_cast<int>(capsules.size());
  samples_.resize(static_cast<std::size_t>(n));
  pairs_of_.resize(static_cast<std::size_t>(n));
  jets_.resize(static_cast<std::size_t>(omp_get_max_threads()));
#pragma omp parallel for schedule(dynamic) if (n > 1)
  for (int c = 0; c < n; ++c) {
    auto& jets = jets_[static_cast<std::size_t>(omp_get_thread_num())];
    capsules[c].stencils->evaluate(capsules[c].x, jets);
    samples_[c].assign(*capsules[c].stencils, jets);
  }
#pragma omp parallel for schedule(dynamic) if (n > 1)
  for (int i = 0; i < n; ++i) {
    auto& found_of_i = pairs_of_[i];
    found_of_i.clear();
    for (int j = i + 1; j < n; ++j) {
      const SurfaceSamples &A = samples_[i], &B = samples_[j];
      ContactPair best{i, j, range_, {}, {}};
      bool found = false;
      for_each_close_image(A.lo, A.hi, B.lo, B.hi, Lx_, Lz_, range_, [&](const Vec3& shift) {
        double gap = 0;
        Vec3 where;
        if (pair_gap(A, B, shift, range_, gap, where) && gap < best.gap) {
          best.gap = gap;
          best.where = where;
          best.shift = shift;
          found = true;
        }
      });
      if (found) found_of_i.push_back(best);
    }
  }
  pairs_.clear();
  for (const auto& p : pairs_of_) pairs_.insert(pairs_.end(), p.begin(), p.end());  // in (a, b) order
  return pairs_;
}

}  // namespace capsflow::sim
