#pragma once
// summary.json's top-level `pair` object for runs with exactly two capsules
// (docs/pairs.md): the outcome of the encounter (crossing, reversing,
// rotation, collision, undetermined) and the offsets, shift and minimum gap in
// units of a, from RUN/capsules.csv (columns t, capsule, cx, cy, cz, volume,
// read by name) and RUN/contacts.csv when it exists.
#include <filesystem>
#include <optional>

#include "capsflow/analysis/trajectory.hpp"
#include "capsflow/config/config.hpp"
#include "capsflow/io/json_writer.hpp"

namespace capsflow::app {

// The analysis of a two-capsule run directory; nullopt if capsules.csv is
// missing, unreadable, lacks a needed column or does not hold two capsules.
// `min_gap_from_contacts`: set to whether the gap came from contacts.csv.
std::optional<analysis::PairResult> analyse_pair_run(const std::filesystem::path& run_dir, double Lx, double Lz,
                                                     bool* min_gap_from_contacts = nullptr);

// Sets summary["pair"] when the run has exactly two capsules and its time series can be read.
void add_pair_summary(const std::filesystem::path& run_dir, const config::Config& cfg, io::JsonObject& summary);

}  // namespace capsflow::app
