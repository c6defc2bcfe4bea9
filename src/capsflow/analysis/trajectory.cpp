#include "capsflow/analysis/trajectory.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace capsflow::analysis {

const char* to_string(PairOutcome o) {
  switch (o) {
    case PairOutcome::crossing: return "crossing";
    case PairOutcome::reversing: return "reversing";
    case PairOutcome::rotation: return "rotation";
    case PairOutcome::collision: return "collision";
    case PairOutcome::undetermined: return "undetermined";
  }
  return "undetermined";
}

std::vector<double> unwrap_periodic(const std::vector<double>& x, double L) {
  std::vector<double> out(x);
  double offset = 0;
  for (std::size_t i = 1; i < x.size(); ++i) {
    const double jump = x[i] - x[i - 1];
    if (jump > 0.5 * L) offset -= L;  // left through x = -L/2, reappeared at +L/2
    else if (jump < -0.5 * L) offset += L;
    out[i] = x[i] + offset;
  }
  return out;
}

namespace {

double nearest_image(double d, double L) { return d - L * std::round(d / L); }

int sign(double v) { return (v > 0) - (v < 0); }

}  // namespace

RelativeTrajectory relative_trajectory(const std::vector<double>& t, const std::vector<Vec3>& c0,
                                       const std::vector<Vec3>& c1, double Lx, double Lz) {
  const std::size_t n = std::min({t.size(), c0.size(), c1.size()});
  std::vector<double> x0(n), x1(n), z0(n), z1(n);
  for (std::size_t i = 0; i < n; ++i) {
    x0[i] = c0[i].x;
    x1[i] = c1[i].x;
    z0[i] = c0[i].z;
    z1[i] = c1[i].z;
  }
  x0 = unwrap_periodic(x0, Lx);
  x1 = unwrap_periodic(x1, Lx);
  RelativeTrajectory r;
  r.t.assign(t.begin(), t.begin() + static_cast<long>(n));
  for (std::size_t i = 0; i < n; ++i) {
    r.dx.push_back(x0[i] - x1[i]);
    r.dy.push_back(c0[i].y - c1[i].y);
    const double ex = nearest_image(r.dx.back(), Lx), ez = nearest_image(z0[i] - z1[i], Lz);
    r.distance.push_back(std::sqrt(ex * ex + r.dy.back() * r.dy.back() + ez * ez));
  }
  return r;
}

PairResult classify_pair(const RelativeTrajectory& r, const GapSource& source, const PairCriteria& criteria) {
  PairResult res;
  const std::size_t n = r.dx.size();
  if (n < 2) {
    res.reason = "fewer than two samples";
    return res;
  }
  const double dx0 = r.dx[0], dy0 = r.dy[0];
  const int sx = sign(dx0), sy = sign(dy0);
  res.initial_offset = std::abs(dy0);
  // The first sign change of dx (crossing) and of dy (reversing), over the whole series.
  std::size_t first_dx = n, first_dy = n;
  for (std::size_t i = 1; i < n; ++i) {
    if (first_dx == n && sx != 0 && sign(r.dx[i]) == -sx) first_dx = i;
    if (first_dy == n && sy != 0 && sign(r.dy[i]) == -sy) first_dy = i;
  }
  // The encounter ends once |dx| is back to |dx0| after the first event: in a periodic box
  // the next image of the partner is then as close as the partner was at the start.
  const std::size_t first = std::min(first_dx, first_dy);
  std::size_t end = n - 1;
  for (std::size_t i = first + 1; i < n; ++i)
    if (std::abs(r.dx[i]) >= std::abs(dx0)) {
      end = i;
      break;
    }
  // Angle turned by (dx, dy) over the whole run, unwrapped (an orbit goes on past the
  // encounter window; dx is continuous, so passing periodic images adds no turning).
  double turning = 0;
  for (std::size_t i = 1; i < n; ++i) {
    const double a = std::atan2(r.dy[i], r.dx[i]) - std::atan2(r.dy[i - 1], r.dx[i - 1]);
    turning += std::remainder(a, 2 * std::numbers::pi);
  }
  res.turning = turning;
  // Gap: measured where available, else centroid distance minus the equivalent radii.
  bool aligned_contact = false;
  res.min_gap = 1e300;
  for (std::size_t i = 0; i <= end; ++i) {
    const double measured = source.gap && i < source.gap->size() ? (*source.gap)[i] : std::nan("");
    const double g = std::isfinite(measured) ? measured : r.distance[i] - source.radii;
    res.min_gap = std::min(res.min_gap, g);
    if (g < criteria.collision_gap && std::abs(r.dy[i]) < criteria.aligned_dy) aligned_contact = true;
  }
  res.final_offset = std::abs(r.dy[end]);
  res.shift = res.final_offset - res.initial_offset;
  const bool dx_flipped = first_dx <= end, dy_flipped = first_dy <= end;
  // Separated again: |dx| back to a fraction of |dx0| after the first event.
  bool separated = false;
  if (first < n)
    for (std::size_t i = first; i <= end; ++i)
      if (std::abs(r.dx[i]) >= criteria.separated_fraction * std::abs(dx0)) separated = true;
  const std::string settled = separated ? "" : " (not yet separated at the end of the run: offsets provisional)";
  if (std::abs(turning) >= 2 * std::numbers::pi) {
    res.outcome = PairOutcome::rotation;
    res.reason = fmt::format("the relative position turned through {:.2f} rad (>= 2 pi)", turning);
  } else if (dx_flipped && !dy_flipped) {
    res.outcome = PairOutcome::crossing;
    res.reason = fmt::format("dx changed sign at t = {:.4g} while dy kept its sign", r.t[first_dx]) + settled;
  } else if (dy_flipped && !dx_flipped) {
    res.outcome = PairOutcome::reversing;
    res.reason = fmt::format("dy changed sign at t = {:.4g} while dx kept its sign", r.t[first_dy]) + settled;
  } else if (dx_flipped && dy_flipped && separated && sign(r.dy[end]) == sy) {
    // Near y0c a pair starts to reverse (dy dips through zero), recovers and then passes: it
    // ends on the far side in x with dy of its initial sign, and apart again (seen at
    // Ly = 5a, y0 = 0.3625, docs/pairs.md). An orbit in progress would end with dy reversed.
    res.outcome = PairOutcome::crossing;
    res.reason = fmt::format("dx changed sign at t = {:.4g} and the pair separated with dy of its initial sign "
                             "(dy changed sign on the way: a reversal that did not complete)",
                             r.t[first_dx]);
  } else if (dx_flipped && dy_flipped) {
    res.outcome = PairOutcome::undetermined;
    res.reason = fmt::format("dx and dy both changed sign (turned {:.2f} rad, less than a full orbit): run longer", turning);
  } else if (aligned_contact) {
    res.outcome = PairOutcome::collision;
    res.reason = fmt::format("gap below {} a with |dy| below {} a, neither passing nor reversing", criteria.collision_gap,
                             criteria.aligned_dy);
  } else {
    res.outcome = PairOutcome::undetermined;
    res.reason = "neither dx nor dy changed sign: the encounter has not happened yet (run longer)";
  }
  return res;
}

}  // namespace capsflow::analysis
