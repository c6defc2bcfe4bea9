#pragma once
// Two-capsule trajectories (Le & Tan 2014, section 3.3, Figs. 12-18): the
// relative trajectory of the centroids and its classification into
// crossing, reversing, rotation (orbiting) and head-on collision
// (criteria in docs/pairs.md, "Classification").
//
// Relative position r = c0 - c1 (capsule 0 minus capsule 1), r = (dx, dy) in
// the shear plane. In the paper's set-up capsule 0 starts at (-x0, y0) and
// capsule 1 at (x0, -y0): dx0 = -2 x0, dy0 = 2 y0. Offsets are |dy| in units
// of a (the full cross-stream separation, 2 y0 at the start).
#include <optional>
#include <string>
#include <vector>

#include "capsflow/core/vec3.hpp"

namespace capsflow::analysis {

enum class PairOutcome { crossing, reversing, rotation, collision, undetermined };
const char* to_string(PairOutcome o);

// x of one centroid series made continuous across the periodic boundary: a
// jump of more than Lx/2 between two samples is taken as a wrap and undone.
// Already continuous series (the simulation does not wrap its markers) are
// returned unchanged.
std::vector<double> unwrap_periodic(const std::vector<double>& x, double Lx);

struct RelativeTrajectory {
  std::vector<double> t, dx, dy;  // [1/shear rate], [a], [a]
  std::vector<double> distance;   // |c0 - c1| in 3-D (nearest image in x and z) [a]
};

// From the two centroid series at the same times (t, c0, c1); x and z are
// unwrapped first. dx keeps its continuous history (it is not folded back
// into (-Lx/2, Lx/2]); `distance` uses the nearest image.
RelativeTrajectory relative_trajectory(const std::vector<double>& t, const std::vector<Vec3>& c0,
                                       const std::vector<Vec3>& c1, double Lx, double Lz);

struct PairCriteria {
  // The pair has separated again once |dx| is back to this fraction of |dx0| [1].
  double separated_fraction = 0.5;
  // Collision: gap below this [a] while |dy| is below `aligned_dy` [a].
  double collision_gap = 0.05;
  double aligned_dy = 0.25;
};

struct PairResult {
  PairOutcome outcome = PairOutcome::undetermined;
  double initial_offset = 0;  // |dy| at the start [a]
  double final_offset = 0;    // |dy| at the end of the encounter [a] (see docs/pairs.md)
  double shift = 0;           // final_offset - initial_offset [a]
  double min_gap = 0;         // smallest membrane gap [a]
  double turning = 0;         // angle turned by r in the shear plane [rad], counter-clockwise positive
  std::string reason;         // one line: why this outcome
};

// `gap`: the membrane gap at the same times, or the sum of the two
// equivalent radii to subtract from `distance` when no gap was measured
// (min_gap = min |c0 - c1| - radii; the same definition is used for the
// collision test).
struct GapSource {
  std::optional<std::vector<double>> gap;  // [a], one per sample (NaN: not measured, i.e. beyond the contact range)
  double radii = 2.0;                      // R0 + R1 [a]
};

PairResult classify_pair(const RelativeTrajectory& r, const GapSource& gap, const PairCriteria& criteria = {});

}  // namespace capsflow::analysis
