#include "pair_summary.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numbers>
#include <string>
#include <vector>

namespace capsflow::app {

namespace {

// A CSV file with a header line, numbers only, columns found by name.
// (Minimal on purpose: to be replaced by a shared io reader when there is one.)
struct Table {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return static_cast<int>(i);
    return -1;
  }
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cell);
      cell.clear();
    } else if (c != '\r') {
      cell += c;
    }
  }
  out.push_back(cell);
  return out;
}

std::optional<Table> read_table(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  Table t;
  std::string line;
  if (!std::getline(in, line)) return std::nullopt;
  t.names = split(line);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto cells = split(line);
    if (cells.size() != t.names.size()) continue;  // a row cut short by a crash
    std::vector<double> row;
    for (const auto& c : cells) row.push_back(std::strtod(c.c_str(), nullptr));
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace

std::optional<analysis::PairResult> analyse_pair_run(const std::filesystem::path& run_dir, double Lx, double Lz,
                                                     bool* min_gap_from_contacts) {
  const auto caps = read_table(run_dir / "capsules.csv");
  if (!caps) return std::nullopt;
  const int ct = caps->column("t"), cc = caps->column("capsule"), cx = caps->column("cx"), cy = caps->column("cy"),
            cz = caps->column("cz"), cv = caps->column("volume");
  if (ct < 0 || cc < 0 || cx < 0 || cy < 0 || cz < 0) return std::nullopt;
  // Rows come in output steps, one per capsule; pair them by time.
  std::vector<double> t;
  std::vector<Vec3> c0, c1;
  double volume[2] = {0, 0};
  for (const auto& row : caps->rows) {
    const int k = static_cast<int>(row[cc]);
    if (k < 0 || k > 1) return std::nullopt;  // not a two-capsule run
    const Vec3 c{row[cx], row[cy], row[cz]};
    if (k == 0) {
      t.push_back(row[ct]);
      c0.push_back(c);
    } else if (c1.size() < c0.size()) {
      c1.push_back(c);
    }
    if (cv >= 0 && volume[k] == 0) volume[k] = row[cv];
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
  if (const auto con = read_table(run_dir / "contacts.csv")) {
    const int gt = con->column("t"), ga = con->column("capsule_a"), gb = con->column("capsule_b"), gg = con->column("gap");
    if (gt >= 0 && ga >= 0 && gb >= 0 && gg >= 0) {
      std::map<double, double> at;  // t -> gap of the pair (0, 1)
      for (const auto& row : con->rows)
        if (row[ga] == 0 && row[gb] == 1) at[row[gt]] = row[gg];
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
