#include "motion_summary.hpp"

#include <cmath>
#include <string>

#include "capsflow/core/error.hpp"

namespace capsflow::app {

io::JsonObject motion_json(const analysis::MotionResult& r) {
  io::JsonObject j;
  j.set("regime", analysis::to_string(r.regime))
      .set("mean_theta", r.mean_theta)
      .set("swing_amplitude", r.swing_amplitude)
      .set("period", r.period)
      .set("tank_treading_frequency", r.tank_treading_frequency)
      .set("flips", r.flips)
      .set("swings", r.swings)
      .set("analysed_from", r.analysed_from)
      .set("sequence", r.sequence)
      .set("changed_at", r.changed_at)
      .set("reason", r.reason);
  return j;
}

analysis::MotionResult capsule_motion(const io::CsvTable& table, int capsule, const analysis::MotionOptions& options) {
  for (const char* needed : {"t", "capsule", "theta"})
    if (!table.has(needed)) {
      analysis::MotionResult r;
      r.mean_theta = r.swing_amplitude = r.period = r.tank_treading_frequency = r.changed_at = std::nan("");
      r.reason = std::string(table.source()) + " has no column '" + needed + "'";
      return r;
    }
  const auto& t = table.column("t");
  const auto& index = table.column("capsule");
  const auto& theta = table.column("theta");
  const bool has_phase = table.has("phase");  // columns added later are optional
  const std::vector<double> none;
  const auto& phase = has_phase ? table.column("phase") : none;
  std::vector<double> ct, ctheta, cphase;
  for (std::size_t i = 0; i < table.rows(); ++i) {
    if (index[i] != capsule || !std::isfinite(t[i]) || !std::isfinite(theta[i])) continue;
    ct.push_back(t[i]);
    ctheta.push_back(theta[i]);
    if (has_phase) cphase.push_back(phase[i]);
  }
  // A phase column with gaps (NaN) cannot give a rate: classify from theta alone.
  for (double p : cphase)
    if (!std::isfinite(p)) {
      cphase.clear();
      break;
    }
  return analysis::classify_motion(ct, ctheta, cphase, options);
}

void add_motion_summaries(const std::filesystem::path& run_dir, std::vector<io::JsonObject>& capsules) {
  const auto file = run_dir / "capsules.csv";
  if (capsules.empty() || !std::filesystem::exists(file)) return;
  try {
    const auto table = io::CsvTable::read(file);
    for (std::size_t c = 0; c < capsules.size(); ++c)
      capsules[c].set("motion", motion_json(capsule_motion(table, static_cast<int>(c))));
  } catch (const IoError&) {
    // An unreadable series leaves the summary without motion (post_analysis.hpp).
  }
}

}  // namespace capsflow::app
