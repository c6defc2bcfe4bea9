#pragma once
// The `motion` object of every capsule in summary.json: the regime of its
// motion (analysis/motion) from the whole of RUN/capsules.csv.
#include <filesystem>
#include <vector>

#include "capsflow/analysis/motion.hpp"
#include "capsflow/io/csv_table.hpp"
#include "capsflow/io/json_writer.hpp"

namespace capsflow::app {

// The motion object of one classification: regime, mean_theta [rad],
// swing_amplitude [rad], period [1/shear rate], tank_treading_frequency
// [rad per unit shear strain], flips, swings, analysed_from [1/shear rate],
// reason. Numbers that do not apply are null.
io::JsonObject motion_json(const analysis::MotionResult& r);

// Classifies capsule `capsule` from a table with columns t, capsule, theta
// and (optional) phase, found by name; without phase the frequency is null.
analysis::MotionResult capsule_motion(const io::CsvTable& table, int capsule,
                                      const analysis::MotionOptions& options = {});

// Sets `motion` in each of `capsules` (index = capsule number) from
// run_dir/capsules.csv; adds nothing when the file is missing or unreadable.
void add_motion_summaries(const std::filesystem::path& run_dir, std::vector<io::JsonObject>& capsules);

}  // namespace capsflow::app
