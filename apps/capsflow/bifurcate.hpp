#pragma once
// `capsflow bifurcate BIF.toml`: the critical initial offset y0c between
// reversing and crossing of a capsule pair at (x_a, y0, z_a), (x_b, -y0, z_b)
// (the base's two [[capsule]] centres with their y replaced), by bisection
// on y0 for one or several channel heights Ly and membrane stiffnesses G
// (one curve of Le & Tan's Fig. 14 per G), each evaluation a run whose
// outcome is summary.json's `pair.outcome`. Format: docs/campaigns.md.
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "campaign_file.hpp"
#include "case_runner.hpp"

namespace capsflow::app {

struct BifurcationFile {
  CampaignCommon common;
  double y_low = 0, y_high = 0;  // [a] bracket: expected reversing, crossing
  double tolerance = 0;          // [a] final bracket width
  int max_evaluations = 30;      // per height
  std::vector<double> heights;   // Ly [a]; the base's when not given
  // G of both capsules, one bisection per value and height; empty: the base's G
  // (and the run directories without a G level, as before the key existed).
  std::vector<double> G_values;
  // The pair outcomes counted as below y0c and above it (docs/pairs.md,
  // "Classification"); any other outcome stops that bisection.
  std::vector<std::string> reversing_outcomes{"reversing"};
  std::vector<std::string> crossing_outcomes{"crossing"};
  // time.t_end of an evaluation = max(base t_end, t_end_factor * |x_b - x_a| / (2 y0)):
  // the pair closes its x-separation at the relative speed 2 y0 (shear rate 1).
  std::optional<double> t_end_factor;
  double t_end = 0;                   // the base's time.t_end [1/shear rate]
  // From the base configuration (with `set`):
  std::array<double, 3> size{};       // domain.size [a]
  std::array<std::int64_t, 3> cells{};  // grid.cells
  std::array<double, 3> center_a{}, center_b{};  // the two capsules' centres [a]
  double G = 0;                       // capsule 0's G, for the table
};

// Reads and validates (ConfigError listing every problem).
BifurcationFile read_bifurcation_file(const std::filesystem::path& file,
                                      const std::optional<std::filesystem::path>& out = std::nullopt);

// The run of one evaluation: domain.size.y = Ly (grid.cells.y scaled to keep
// the wall-normal spacing), the centres' y = +y0 and -y0, with G both
// capsules' G (in ROOT/G_<G>/Ly_<Ly>/y0_<y0>), and with t_end_factor a
// time.t_end long enough for the approach.
CaseSpec bifurcation_case(const BifurcationFile& bif, double Ly, double y0, std::optional<double> G = std::nullopt);

struct BifurcateOptions {
  std::filesystem::path file;
  std::optional<std::filesystem::path> out;
  std::optional<int> jobs;
  bool dry_run = false;  // validate and list the first evaluations, run nothing
};

// Writes ROOT/bifurcation.csv and ROOT/evaluations.csv; exit code 0 when
// every height converged, else 6 (documented in docs/campaigns.md).
int run_bifurcate(const BifurcateOptions& options);

}  // namespace capsflow::app
