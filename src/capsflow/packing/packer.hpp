#pragma once
// Random packing of identical capsules in the wall-bounded periodic box:
// random non-overlapping centres and orientations at a target volume
// fraction, with a least gap between capsules and a least distance to the
// walls, reproducible from a seed.
//
// Method: hard-body Monte Carlo with growth (after Lubachevsky & Stillinger,
// J. Stat. Phys. 60, 561, 1990, in its Monte Carlo form). All bodies share
// a scale s <= 1 about their centres:
//   1. random sequential addition at s = s0 (uniform centres, orientations
//      uniform on SO(3) by Shoemake's quaternion construction), s0 halved
//      until N bodies fit;
//   2. sweeps of trial moves (a uniform translation in a cube and a rotation
//      by a uniform angle about a uniform axis, both symmetric proposals),
//      each accepted if the moved body overlaps no other and stays clear of
//      the walls; step sizes adapt towards 40 % acceptance;
//   3. after each sweep, s grows halfway to the largest scale the present
//      configuration allows (pairs: s sqrt(F_AB), walls: exact extent), or
//      to 1 when that allows 1.
// Because moves are symmetric and accepted on non-overlap only, the bodies
// sample the uniform (hard-body equilibrium) distribution of the current
// scale: orientations stay uniform in the bulk; walls favour cells lying
// parallel to them, as a hard-body fluid does.
// Pairs are tested on bounding ellipsoids of the shape grown by min_gap / 2
// (bodies.hpp), walls on the exact shape: every membrane point keeps at least
// wall_gap from the walls, and two capsules at least min_gap from each
// other. Periodic images in x and z are included.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "capsflow/core/rotation.hpp"
#include "capsflow/packing/bodies.hpp"

namespace capsflow::packing {

struct PackingRequest {
  Shape shape;
  int count = 0;
  Vec3 box{16, 4, 16};     // Lx, Ly, Lz [a]; walls at y = +-Ly/2, x and z periodic and centred
  double min_gap = 0.1;    // least capsule-capsule distance [a]
  double wall_gap = 0.3;   // least membrane-wall distance [a]
  std::uint64_t seed = 1;
  long max_sweeps = 20000;
  // Called every 100 sweeps with the sweep and the scale reached (1 = full size), if set.
  std::function<void(long sweep, double scale)> progress;
};

struct Placement {
  Vec3 center;        // [a]; x in [-Lx/2, Lx/2), z in [-Lz/2, Lz/2)
  Quaternion rotation;  // body frame -> box frame
};

struct PackingResult {
  std::vector<Placement> placements;
  double volume_fraction = 0;  // count * shape volume / box volume
  long sweeps = 0;             // Monte Carlo sweeps used
};

// Volume fraction N V / (Lx Ly Lz) of a request.
double volume_fraction(const PackingRequest& request);

// Throws ConfigError when the request is impossible or not reached within
// max_sweeps (saying the scale and volume fraction reached).
PackingResult pack(const PackingRequest& request);

// Checks a packing independently of how it was made: walls by the exact
// extent, pairs by the bounding ellipsoids (with periodic images). Returns
// "" when it holds, else the first violation.
std::string check_packing(const PackingRequest& request, const std::vector<Placement>& placements);

// The orientation as the configuration writes it, and the rotation matrix
// built back from that (what the capsule set-up will apply).
AxisAngle orientation_of(const Placement& p);
Mat3 rotation_matrix(const AxisAngle& o);

}  // namespace capsflow::packing
