#include "mesh_command.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "capsflow/config/config.hpp"
#include "capsflow/config/loader.hpp"
#include "capsflow/core/error.hpp"
#include "capsflow/io/checkpoint.hpp"
#include "capsflow/mesh/quality.hpp"
#include "capsflow/sim/simulation.hpp"
#include "capsflow/subdivision/surface_geometry.hpp"

namespace fs = std::filesystem;

namespace capsflow::app {
namespace {

constexpr double degrees = 180.0 / M_PI;

struct Angles {
  double control = 0, limit = 0;  // smallest corner angles [deg]
};

Angles smallest_angles(const sim::Capsule& cap, const std::vector<Vec3>& control) {
  const mesh::Topology topology(cap.mesh.faces, static_cast<int>(control.size()));
  const auto limits = subdivision::vertex_limits(topology, cap.mesh.faces, control, cap.stencils->mode());
  return {mesh::mesh_quality(cap.mesh.faces, control).min_angle * degrees,
          mesh::mesh_quality(cap.mesh.faces, limits.position).min_angle * degrees};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// A checkpoint file lies in RUN/checkpoint/; a directory is the run itself.
io::CheckpointRead checkpoint_of(const fs::path& given, fs::path& run_dir) {
  if (fs::is_directory(given)) {
    run_dir = given;
    return io::read_latest_checkpoint(given);
  }
  if (!fs::is_regular_file(given)) throw IoError(fmt::format("{}: neither a run directory nor a checkpoint file", given.string()));
  run_dir = fs::absolute(given).parent_path().parent_path();
  return {io::read_checkpoint(given), given, {}};
}

}  // namespace

std::string mesh_health_report(const fs::path& run_or_checkpoint) {
  fs::path run_dir;
  const io::CheckpointRead ck = checkpoint_of(run_or_checkpoint, run_dir);
  const fs::path config_file = run_dir / "config.toml";
  if (!fs::exists(config_file))
    throw IoError(fmt::format("{}: no config.toml beside the checkpoint (looked in {})", run_or_checkpoint.string(), run_dir.string()));
  const config::Config cfg = config::build(config::load_file(config_file, {}));
  if (cfg.capsules.empty()) throw ConfigError(fmt::format("{}: a run without capsules has no meshes", config_file.string()));
  sim::Simulation s(cfg, 1, ck.checkpoint.array("simulation").at(0));
  std::vector<std::vector<Vec3>> initial;  // the run's first state, as its configuration builds it
  for (const auto& cap : s.capsules()) initial.push_back(cap.x);
  s.restore_state(ck.checkpoint);

  std::string out = fmt::format("checkpoint {} (step {}, t = {}), {} capsules\n", ck.file.string(), ck.checkpoint.step,
                                ck.checkpoint.t, s.capsules().size());
  out += "smallest corner angle [deg] of the control triangles and of the same triangles through the vertices' limit points\n";
  out += fmt::format("{:>8} {:>9} {:>9} {:>15} {:>13}\n", "capsule", "control", "limit", "start control", "start limit");
  std::vector<double> control, limit;
  std::size_t worst = 0;
  for (std::size_t c = 0; c < s.capsules().size(); ++c) {
    const sim::Capsule& cap = s.capsules()[c];
    const Angles now = smallest_angles(cap, cap.x), start = smallest_angles(cap, initial[c]);
    control.push_back(now.control);
    limit.push_back(now.limit);
    if (now.control < control[worst]) worst = c;
    out += fmt::format("{:>8} {:>9.2f} {:>9.2f} {:>15.2f} {:>13.2f}\n", c, now.control, now.limit, start.control, start.limit);
  }
  out += fmt::format("{:>8} {:>9.2f} {:>9.2f}\n", "median", median(control), median(limit));
  out += fmt::format("{:>8} {:>9.2f} {:>9.2f}   (smallest of each column; the worst control mesh is capsule {})\n", "worst",
                     *std::min_element(control.begin(), control.end()), *std::min_element(limit.begin(), limit.end()), worst);
  return out;
}

}  // namespace capsflow::app
