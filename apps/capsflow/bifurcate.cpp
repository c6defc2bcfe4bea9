#include "bifurcate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>

#include "bifurcate_bisection.hpp"
#include "capsflow/analysis/trajectory.hpp"
#include "capsflow/config/config.hpp"
#include "capsflow/config/loader.hpp"
#include "capsflow/config/value.hpp"
#include "capsflow/core/error.hpp"
#include "capsflow/io/json_reader.hpp"
#include "capsflow/io/run_directory.hpp"
#include "sweep.hpp"

namespace fs = std::filesystem;

namespace capsflow::app {

namespace {

std::string real3(const std::array<double, 3>& v) {
  return fmt::format("[{},{},{}]", config::format_real(v[0]), config::format_real(v[1]), config::format_real(v[2]));
}

std::string label(double x) { return fmt::format("{}", x); }

// The pair outcome a finished run reports; "failed" when it did not finish.
std::string read_outcome(const CaseOutcome& o) {
  if (o.status == CaseStatus::failed) return "failed";
  try {
    const auto j = io::read_json_file(o.spec.run_dir / "summary.json");
    const auto* v = j.at_path("pair.outcome");
    return v && v->as_string() ? *v->as_string() : std::string("undetermined");
  } catch (const IoError&) {
    return "failed";
  }
}

// One bisection: a channel height at one G (nullopt: the base's).
struct Series {
  double Ly;
  std::optional<double> G;
  Bisection bisection;
};

std::string bifurcation_table(const BifurcationFile& bif, const std::vector<Series>& series) {
  std::string out = "Ly,G,y0c,low,high,evaluations,converged,message\n";
  for (const auto& h : series) {
    const auto& b = h.bisection;
    out += fmt::format("{},{},{},{},{},{},{},{}\n", h.Ly, h.G.value_or(bif.G),
                       b.converged() ? label(b.critical()) : std::string(), b.low(), b.high(), b.evaluations(),
                       b.converged() ? "true" : "false", csv_cell(b.message()));
  }
  return out;
}

// The G of each curve: the file's list, or one curve at the base's G (nullopt).
std::vector<std::optional<double>> series_G(const BifurcationFile& bif) {
  std::vector<std::optional<double>> Gs(bif.G_values.begin(), bif.G_values.end());
  if (Gs.empty()) Gs.emplace_back();
  return Gs;
}

std::string series_label(const Series& s) {
  return s.G ? fmt::format("G = {}, Ly = {}", *s.G, s.Ly) : fmt::format("Ly = {}", s.Ly);
}

// The outcome names of the pair analysis that a bisection can count on one side.
std::vector<std::string> pair_outcome_names() {
  using analysis::PairOutcome;
  std::vector<std::string> names;
  for (auto o : {PairOutcome::crossing, PairOutcome::reversing, PairOutcome::rotation, PairOutcome::collision})
    names.emplace_back(analysis::to_string(o));
  return names;
}

// `key = [x, ...]`: a non-empty list of distinct positive numbers (`what` names them).
void read_positive_list(const toml::table& root, const char* key, const char* what, std::vector<double>& into,
                        CampaignProblems& problems) {
  const auto* node = root.get(key);
  if (!node) return;
  const auto* arr = node->as_array();
  if (!arr || arr->empty()) {
    problems.add(node->source(), fmt::format("{}: must be a non-empty list of {}", key, what));
    return;
  }
  for (const auto& v : *arr) {
    const auto x = positive_number(&v);
    if (!x) problems.add(v.source(), fmt::format("{}: every value must be a positive number ({})", key, what));
    else if (std::find(into.begin(), into.end(), *x) != into.end())
      problems.add(v.source(), fmt::format("{}: {} listed twice", key, *x));
    else into.push_back(*x);
  }
}

// `key = ["reversing", ...]`: a non-empty list of distinct outcome names.
void read_outcome_list(const toml::table& root, const char* key, std::vector<std::string>& into,
                       CampaignProblems& problems) {
  const auto* node = root.get(key);
  if (!node) return;
  const auto names = pair_outcome_names();
  const auto allowed = fmt::format("{}", fmt::join(names, ", "));
  const auto* arr = node->as_array();
  if (!arr || arr->empty()) {
    problems.add(node->source(), fmt::format("{}: must be a non-empty list of pair outcomes ({})", key, allowed));
    return;
  }
  into.clear();
  for (const auto& v : *arr) {
    const auto* name = v.as_string();
    if (!name || std::find(names.begin(), names.end(), name->get()) == names.end())
      problems.add(v.source(), fmt::format("{}: {} is not a pair outcome; allowed: {}", key, plain_text(v), allowed));
    else if (std::find(into.begin(), into.end(), name->get()) != into.end())
      problems.add(v.source(), fmt::format("{}: {} listed twice", key, name->get()));
    else
      into.push_back(name->get());
  }
}

}  // namespace

BifurcationFile read_bifurcation_file(const fs::path& file, const std::optional<fs::path>& out) {
  const auto root = parse_campaign_file(file);
  CampaignProblems problems;
  BifurcationFile bif;
  bif.common = read_campaign_common(root, file, {"y_low", "y_high", "tolerance", "heights", "max_evaluations", "t_end_factor", "G",
                                     "reversing_outcomes", "crossing_outcomes"},
                                    fs::path("runs") / file.stem(), problems);
  if (out) bif.common.out = *out;
  const auto number = [&](const char* key, double& into) {
    const auto* node = root.get(key);
    const auto x = positive_number(node);
    if (!node) problems.add(fmt::format("{}: missing (a positive number, in a)", key));
    else if (!x) problems.add(node->source(), fmt::format("{}: must be a positive number (in a)", key));
    else into = *x;
  };
  number("y_low", bif.y_low);
  number("y_high", bif.y_high);
  number("tolerance", bif.tolerance);
  if (bif.y_low > 0 && bif.y_high > 0 && bif.y_low >= bif.y_high)
    problems.add(root.get("y_low")->source(),
                 fmt::format("y_low = {} must be below y_high = {} (y_low is expected to reverse, y_high to cross)",
                             bif.y_low, bif.y_high));
  if (const auto* m = root.get("max_evaluations")) {
    const auto i = m->value_exact<std::int64_t>();
    if (!i || *i < 2 || *i > 1000) problems.add(m->source(), "max_evaluations: must be an integer from 2 to 1000");
    else bif.max_evaluations = static_cast<int>(*i);
  }
  if (const auto* f = root.get("t_end_factor")) {
    if (const auto x = positive_number(f)) bif.t_end_factor = *x;
    else problems.add(f->source(), "t_end_factor: must be a positive number");
  }
  read_positive_list(root, "heights", "channel heights Ly (in a)", bif.heights, problems);
  read_positive_list(root, "G", "membrane stiffnesses G of both capsules", bif.G_values, problems);
  read_outcome_list(root, "reversing_outcomes", bif.reversing_outcomes, problems);
  read_outcome_list(root, "crossing_outcomes", bif.crossing_outcomes, problems);
  for (const auto& name : bif.reversing_outcomes)
    if (std::find(bif.crossing_outcomes.begin(), bif.crossing_outcomes.end(), name) != bif.crossing_outcomes.end())
      problems.add(fmt::format("{} is in both reversing_outcomes and crossing_outcomes: an outcome counts on one side only",
                               name));
  problems.throw_if_any(file);
  // The base: exactly two capsules.
  const auto cfg = config::build(config::load_file(bif.common.base, bif.common.fixed));
  if (cfg.capsules.size() != 2)
    problems.add(fmt::format("base {}: has {} [[capsule]] entries; a pair needs exactly 2", bif.common.base.string(),
                             cfg.capsules.size()));
  else {
    bif.center_a = cfg.capsules[0].center;
    bif.center_b = cfg.capsules[1].center;
    bif.G = cfg.capsules[0].G;
  }
  bif.size = cfg.domain.size;
  bif.t_end = cfg.time.t_end;
  bif.cells = cfg.grid.cells;
  if (bif.heights.empty()) bif.heights.push_back(bif.size[1]);
  problems.throw_if_any(file);
  // Both ends of the bracket must be valid configurations at every height and G.
  for (const auto& G : series_G(bif))
    for (double Ly : bif.heights)
      for (double y : {bif.y_low, bif.y_high}) {
        try {
          (void)bifurcation_case(bif, Ly, y, G);  // its fingerprint builds the configuration
        } catch (const Error& e) {
          problems.add(fmt::format("{}Ly = {}, y0 = {}: {}", G ? fmt::format("G = {}, ", *G) : "", Ly, y, e.what()));
        }
      }
  problems.throw_if_any(file);
  return bif;
}

CaseSpec bifurcation_case(const BifurcationFile& bif, double Ly, double y0, std::optional<double> G) {
  CaseSpec c;
  c.overrides = bif.common.fixed;
  auto size = bif.size;
  auto cells = bif.cells;
  size[1] = Ly;
  cells[1] = std::max<std::int64_t>(4, std::llround(static_cast<double>(bif.cells[1]) * Ly / bif.size[1]));
  auto a = bif.center_a, b = bif.center_b;
  a[1] = y0;
  b[1] = -y0;
  c.overrides.push_back("domain.size=" + real3(size));
  c.overrides.push_back(fmt::format("grid.cells=[{},{},{}]", cells[0], cells[1], cells[2]));
  c.overrides.push_back("capsule[0].center=" + real3(a));
  c.overrides.push_back("capsule[1].center=" + real3(b));
  if (G) {
    c.overrides.push_back("capsule[0].G=" + config::format_real(*G));
    c.overrides.push_back("capsule[1].G=" + config::format_real(*G));
  }
  if (bif.t_end_factor) {
    const double approach = std::abs(bif.center_b[0] - bif.center_a[0]) / (2.0 * y0);
    c.overrides.push_back("time.t_end=" + config::format_real(std::max(bif.t_end, *bif.t_end_factor * approach)));
  }
  const std::string g = G ? "G_" + filesystem_safe(label(*G)) : std::string();
  c.name = (G ? g + "__" : std::string()) + "Ly_" + filesystem_safe(label(Ly)) + "__y0_" + filesystem_safe(label(y0));
  c.run_dir = (G ? bif.common.out / g : bif.common.out) / ("Ly_" + filesystem_safe(label(Ly))) /
              ("y0_" + filesystem_safe(label(y0)));
  c.fingerprint = case_fingerprint(bif.common.base, c.overrides);
  return c;
}

int run_bifurcate(const BifurcateOptions& opt) {
  BifurcationFile bif = read_bifurcation_file(opt.file, opt.out);
  if (opt.jobs) bif.common.jobs = *opt.jobs;
  std::vector<Series> series;
  for (const auto& G : series_G(bif))
    for (double Ly : bif.heights)
      series.push_back({Ly, G,
                        Bisection(bif.y_low, bif.y_high, bif.tolerance, bif.max_evaluations, bif.reversing_outcomes,
                                  bif.crossing_outcomes)});
  std::cout << fmt::format("bifurcate {}: y0 in [{}, {}] to {} for Ly = {}{} in {}; {} at once\n", opt.file.string(),
                           bif.y_low, bif.y_high, bif.tolerance, fmt::join(bif.heights, ", "),
                           bif.G_values.empty() ? std::string() : fmt::format(" and G = {}", fmt::join(bif.G_values, ", ")),
                           bif.common.out.string(), bif.common.jobs);
  if (opt.dry_run) {
    for (const auto& s : series)
      for (double y : {bif.y_low, bif.y_high}) {
        const auto c = bifurcation_case(bif, s.Ly, y, s.G);
        std::cout << fmt::format("  {} {}:", case_is_finished(c.run_dir, c.fingerprint) ? "reuse" : "run  ", c.name);
        for (const auto& o : c.overrides) std::cout << " --set " << o;
        std::cout << '\n';
      }
    return 0;
  }
  fs::create_directories(bif.common.out);
  CaseRunner runner(campaign_runner_options(bif.common));
  std::map<std::string, std::pair<std::size_t, double>> asked;  // case name -> series, y0
  const auto ask = [&](std::size_t i) {
    for (double y : series[i].bisection.queries()) {
      auto spec = bifurcation_case(bif, series[i].Ly, y, series[i].G);
      asked[spec.name] = {i, y};
      runner.submit(std::move(spec));
    }
  };
  for (std::size_t i = 0; i < series.size(); ++i) ask(i);
  std::string evaluations = "Ly,G,y0,outcome,status,run_dir\n";
  while (auto o = runner.wait_next()) {
    const auto [i, y] = asked.at(o->spec.name);
    auto& s = series[i];
    const std::string outcome = read_outcome(*o);
    s.bisection.record(y, outcome);
    std::cout << fmt::format("{}, y0 = {}: {} ({}{})", series_label(s), y, outcome, to_string(o->status),
                             o->status == CaseStatus::finished ? fmt::format(", {:.1f} s", o->wall_seconds) : "");
    if (o->status == CaseStatus::failed) std::cout << ": " << o->message;
    std::cout << std::endl;
    evaluations += fmt::format("{},{},{},{},{},{}\n", s.Ly, s.G.value_or(bif.G), y, outcome, to_string(o->status),
                               csv_cell(o->spec.run_dir.string()));
    ask(i);
    io::write_file_atomic(bif.common.out / "evaluations.csv", evaluations);
    io::write_file_atomic(bif.common.out / "bifurcation.csv", bifurcation_table(bif, series));
  }
  for (auto& s : series) (void)s.bisection.queries();  // lets a finished bracket say so
  io::write_file_atomic(bif.common.out / "bifurcation.csv", bifurcation_table(bif, series));
  bool all = true;
  for (const auto& s : series) {
    std::cout << fmt::format("{}: {}{}\n", series_label(s),
                             s.bisection.converged() ? fmt::format("y0c = {} +- {}; ", s.bisection.critical(),
                                                                   0.5 * (s.bisection.high() - s.bisection.low()))
                                                     : std::string(),
                             s.bisection.message());
    all = all && s.bisection.converged();
  }
  std::cout << fmt::format("bifurcation table {}\n", (bif.common.out / "bifurcation.csv").string());
  return all ? 0 : 6;
}

}  // namespace capsflow::app
