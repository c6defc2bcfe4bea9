#include "pair_summary.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "capsflow/core/error.hpp"
#include "capsflow/io/csv_table.hpp"

namespace capsflow::app {

namespace {

// The table, or none when the file is missing, unreadable or empty (a run
// that failed before its first row): the summary then has no pair entry.
std::optional<io::CsvTable> read_table(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) return std::nullopt;
  try {
    return io::CsvTable::read(file);
  } catch (const IoError&) {
    return std::nullopt;
  }
}

bool has_all(const io::CsvTable& t, std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (!t.has(n)) return false;
  return true;
}

}  // namespace

std::optional<analysis::PairResult> analyse_pair_run(const std::filesystem::path& run_dir, double Lx, double Lz,
                                                     bool* min_gap_from_contacts) {
  const auto caps = read_table(run_dir / "capsules.csv");
  if (!caps || !has_all(*caps, {"t", "capsule", "cx", "cy", "cz"})) return std::nullopt;
  const auto &ct = caps->column("t"), &cc = caps->column("capsule"), &cx = caps->column("cx"), &cy = caps->column("cy"),
             &cz = caps->column("cz");
  const std::vector<double>* cv = caps->has("volume") ? &caps->column("volume") : nullptr;
  // Rows come in output steps, one per capsule; pair them by time.
  std::vector<double> t;
  std::vector<Vec3> c0, c1;
  double volume[2] = {0, 0};
  for (std::size_t r = 0; r < caps->rows(); ++r) {
    const int k = static_cast<int>(cc[r]);
    if (k < 0 || k > 1) return std::nullopt;  // not a two-capsule run
    const Vec3 c{cx[r], cy[r], cz[r]};
    if (k == 0) {
      t.push_back(ct[r]);
      c0.push_back(c);
    } else if (c1.size() < c0.size()) {
      c1.push_back(c);
    }
    if (cv && volume[k] == 0) volume[k] = (*cv)[r];
  }
  const std::size_t n = std::min(c0.size(), c1.size());
  t.resize(n);
  c0.resize(n);
  c1.resize(n);
  const auto r = analysis::relative_trajectory(t, c0, c1, Lx, Lz);
  analysis::GapSource gap;
  // Equivalent radii (3 V / 4 pi)^(1/3) from the first volumes; 1 each if not recorded.
  gap.radii = 0;
  for (double v : volume) gap.radii += v > 0 ? std::cbrt(3.0 * v / (4.0 * std::numbers::pi)) : 1.0;
  bool from_contacts = false;
  if (const auto con = read_table(run_dir / "contacts.csv"); con && has_all(*con, {"t", "capsule_a", "capsule_b", "gap"})) {
    {
      const auto &gt = con->column("t"), &ga = con->column("capsule_a"), &gb = con->column("capsule_b"), &gg = con->column("gap");
      std::map<double, double> at;  // t -> gap of the pair (0, 1)
      for (std::size_t row = 0; row < con->rows(); ++row)
        if (ga[row] == 0 && gb[row] == 1) at[gt[row]] = gg[row];
      std::vector<double> g(n, std::nan(""));
      for (std::size_t i = 0; i < n; ++i)
        if (auto it = at.find(t[i]); it != at.end()) {
          g[i] = it->second;
          from_contacts = true;
        }
      gap.gap = std::move(g);
    }
  }
  if (min_gap_from_contacts) *min_gap_from_contacts = from_contacts;
  return analysis::classify_pair(r, gap);
}

void add_pair_summary(const std::filesystem::path& run_dir, const config::Config& cfg, io::JsonObject& summary) {
  if (cfg.capsules.size() != 2) return;
  bool from_contacts = false;
  const auto res = analyse_pair_run(run_dir, cfg.domain.size[0], cfg.domain.size[2], &from_contacts);
  if (!res) return;
  io::JsonObject p;
  p.set("outcome", analysis::to_string(res->outcome))
      .set("initial_offset", res->initial_offset)
      .set("final_offset", res->final_offset)
      .set("shift", res->shift)
      .set("min_gap", res->min_gap)
      .set("min_gap_source", from_contacts ? "contacts.csv" : "centroid distance minus equivalent radii")
      .set("turning", res->turning)
      .set("reason", res->reason);
  summary.set("pair", p);
}

}  // namespace capsflow::app
