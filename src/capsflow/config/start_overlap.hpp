#pragma once
// Capsules that overlap at the start (the same centre, or overlapping through
// the periodic boundary in x or z) cannot be simulated: the membranes cross
// before the first step. Found when the configuration is built, so that the
// message names the two capsules and their gap instead of a numerical error
// at step 0 that blames the grid.
#include <string>
#include <vector>

#include "capsflow/config/config.hpp"

namespace capsflow::config {

struct StartOverlap {
  std::size_t a, b;  // capsule indices, a < b
  std::string what;  // "capsule[0] and capsule[1] overlap at the start: ..."
};

// Every overlapping pair.
// Spheres and ellipsoids are tested exactly (Perram-Wertheim contact
// function); a biconcave cell by the ball inscribed at its centre, so that a
// pair reported surely overlaps and a close but separate pair never is.
std::vector<StartOverlap> start_overlaps(const Config& cfg);

}  // namespace capsflow::config
