#include "analyze_command.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "capsflow/config/loader.hpp"
#include "capsflow/core/error.hpp"
#include "capsflow/io/csv_table.hpp"
#include "capsflow/io/json_writer.hpp"
#include "capsflow/io/run_directory.hpp"

namespace fs = std::filesystem;

namespace capsflow::app {

namespace {

}  // namespace

analysis::Trajectories read_trajectories(const fs::path& file) {
  const io::CsvTable table = io::CsvTable::read(file);  // IoError when unreadable, empty, or a column is missing
  const auto &ct = table.column("t"), &cc = table.column("capsule"), &cx = table.column("cx"), &cy = table.column("cy"),
             &cz = table.column("cz");
  analysis::Trajectories tr;
  std::vector<std::vector<std::pair<std::size_t, Vec3>>> rows;  // per time: (capsule, centroid)
  for (std::size_t r = 0; r < table.rows(); ++r) {
    for (double v : {ct[r], cc[r], cx[r], cy[r], cz[r]})
      if (!std::isfinite(v)) throw IoError(fmt::format("'{}': row {} has a cell that is not a number", file.string(), r + 2));
    if (tr.t.empty() || ct[r] != tr.t.back()) {
      tr.t.push_back(ct[r]);
      rows.emplace_back();
    }
    rows.back().push_back({static_cast<std::size_t>(cc[r]), {cx[r], cy[r], cz[r]}});
  }
  if (rows.empty()) throw IoError(fmt::format("'{}' has no rows", file.string()));
  const std::size_t n = rows.front().size();
  if (rows.back().size() < n) {  // the run stopped while writing this time
    rows.pop_back();
    tr.t.pop_back();
  }
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (rows[k].size() != n)
      throw IoError(fmt::format("'{}': {} rows at t = {}, {} at the first time", file.string(), rows[k].size(), tr.t[k], n));
    std::vector<Vec3> x(n);
    for (const auto& [c, p] : rows[k]) {
      if (c >= n) throw IoError(fmt::format("'{}': capsule index {} at t = {} out of range", file.string(), c, tr.t[k]));
      x[c] = p;
    }
    tr.x.push_back(std::move(x));
  }
  return tr;
}

namespace {

io::JsonObject estimate_json(const analysis::Estimate& e) {
  io::JsonObject j;
  j.set("value", e.value).set("ci95", std::vector<double>{e.lo, e.hi});
  return j;
}

std::string diffusion_csv(const analysis::VarianceSeries& s) {
  std::string out = "t,lag,sigma2_x,sigma2_y,sigma2_z\n";
  for (std::size_t k = 0; k < s.t.size(); ++k)
    out += fmt::format("{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", s.t[k], s.lag[k], s.sigma2[k].x, s.sigma2[k].y,
                       s.sigma2[k].z);
  return out;
}

io::JsonObject diffusion_json(const analysis::DiffusionResult& r) {
  io::JsonObject j;
  j.set("equation", "sigma_i^2 = <(dx_i)^2> - <dx_i>^2 over capsules, dx_i since t_ref (Le & Tan 2014, eq. 4.1)")
      .set("axes", "x flow, y wall-normal (the paper's z), z vorticity (the paper's y)")
      .set("t_ref", r.t_ref)
      .set("window", std::vector<double>{r.window_lo, r.window_hi})
      .set("window_points", r.window_points)
      .set("capsules", static_cast<std::int64_t>(r.capsules))
      .set("bootstrap_resamples", r.bootstrap)
      .set("interval", "95 % bootstrap over capsules (percentiles 2.5 and 97.5)");
  if (!r.window_note.empty()) j.set("window_note", r.window_note);
  const std::pair<const char*, const analysis::DirectionResult*> dirs[3] = {{"x", &r.x}, {"y", &r.y}, {"z", &r.z}};
  for (const auto& [name, d] : dirs) {
    j.set(fmt::format("alpha_{}", name), estimate_json(d->alpha));
    j.set(fmt::format("D_{0}{0}", name), estimate_json(d->D));
  }
  return j;
}

}  // namespace

std::string analyze_run(const AnalyzeOptions& opt) {
  const fs::path csv = opt.run_dir / "capsules.csv";
  analysis::Trajectories tr = read_trajectories(csv);
  const config::ResolvedConfig cfg = config::load_file(opt.run_dir / "config.toml");
  const auto L = std::get<config::Real3>(cfg.find("domain", "size")->value);
  analysis::unwrap_periodic(tr, L[0], L[2]);
  analysis::DiffusionOptions dopt;
  dopt.t_ref = opt.reference_time;
  if (opt.window) {
    dopt.window_lo = opt.window->first;
    dopt.window_hi = opt.window->second;
  }
  dopt.bootstrap = opt.bootstrap;
  const analysis::DiffusionResult r = analysis::analyse_diffusion(tr, dopt);
  fs::create_directories(opt.run_dir / "analysis");
  io::write_file_atomic(opt.run_dir / "analysis" / "diffusion.csv", diffusion_csv(r.series));
  io::write_file_atomic(opt.run_dir / "analysis" / "diffusion.json", diffusion_json(r).dump() + "\n");

  std::string out = fmt::format(
      "diffusion of {} capsules, t_ref = {}, fits over lag [{}, {}] ({} outputs), 95 % bootstrap intervals\n",
      r.capsules, r.t_ref, r.window_lo, r.window_hi, r.window_points);
  if (!r.window_note.empty()) out += "note: " + r.window_note + "\n";
  const std::pair<const char*, const analysis::DirectionResult*> dirs[3] = {
      {"x (flow)", &r.x}, {"y (wall-normal; paper's z)", &r.y}, {"z (vorticity; paper's y)", &r.z}};
  for (const auto& [name, d] : dirs)
    out += fmt::format("  {:<28} alpha = {:.4f} [{:.4f}, {:.4f}]   D = {:.4g} [{:.4g}, {:.4g}] a^2 shear rate\n", name,
                       d->alpha.value, d->alpha.lo, d->alpha.hi, d->D.value, d->D.lo, d->D.hi);
  out += fmt::format("wrote {} and {}\n", (opt.run_dir / "analysis" / "diffusion.csv").string(),
                     (opt.run_dir / "analysis" / "diffusion.json").string());
  return out;
}

}  // namespace capsflow::app
