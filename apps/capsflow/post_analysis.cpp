#include "post_analysis.hpp"

#include "motion_summary.hpp"
#include "pair_summary.hpp"

namespace capsflow::app {

void add_run_analyses(const std::filesystem::path& run_dir, const config::Config& cfg,
                      std::vector<io::JsonObject>& capsules, io::JsonObject& summary) {
  // Per-capsule motion (analysis/motion) and pair trajectories (analysis/trajectory) hook in here.
  add_motion_summaries(run_dir, capsules);
  add_pair_summary(run_dir, cfg, summary);
}

}  // namespace capsflow::app
