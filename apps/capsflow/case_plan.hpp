#pragma once
// What a configuration means in numbers before anything runs: grid spacing,
// mesh sizes, the paper's groups in both conventions, wall clearances, volume
// fraction, and warnings for set-ups the method cannot resolve.
#include <optional>
#include <string>
#include <vector>

#include "capsflow/config/config.hpp"

namespace capsflow::app {

struct CapsulePlan {
  long long vertices = 0;                   // control points
  long long elements = 0;                   // triangles
  std::optional<double> mean_edge;          // [a], sphere only (geodesic estimate)
  std::optional<double> wall_gap;           // [a], distance of the membrane to the nearer wall
  std::optional<double> volume;             // [a^3]
};

struct CasePlan {
  config::Real3 spacing{};                  // h_x, h_y, h_z [a]
  long long cells = 0;
  std::vector<CapsulePlan> capsules;
  std::optional<double> volume_fraction;    // of the box, when every capsule volume is known
  double memory = 0;                        // bytes the fluid arrays need at least (memory_check.hpp)
  std::vector<std::string> warnings;
};

// Vertices and triangles of a geodesic sphere: base polyhedron refined `level`
// times (each refinement splits every triangle into four).
long long geodesic_elements(config::MeshBase base, int level);
long long geodesic_vertices(config::MeshBase base, int level);

CasePlan make_plan(const config::Config& cfg);
std::string describe(const config::Config& cfg, const CasePlan& plan);

}  // namespace capsflow::app
