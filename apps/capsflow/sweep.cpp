#include "sweep.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <map>

#include "capsflow/core/error.hpp"
#include "capsflow/io/json_reader.hpp"
#include "capsflow/io/run_directory.hpp"

namespace fs = std::filesystem;

namespace capsflow::app {

namespace {

// Flattens [parameters] into dotted key paths: "capsule.0.G" = [...] (a
// quoted key) and capsule.0.G = [...] (nested tables) mean the same.
void collect_parameters(const toml::table& table, const std::string& prefix, SweepFile& sweep,
                        CampaignProblems& problems) {
  for (auto&& [k, node] : table) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = node.as_table()) {
      collect_parameters(*sub, key, sweep, problems);
      continue;
    }
    const auto* arr = node.as_array();
    if (!arr || arr->empty() || arr->is_array_of_tables()) {
      problems.add(node.source(), fmt::format("parameters.\"{}\": must be a non-empty list of values, e.g. [0.5, 1.0, 2.0]", key));
      continue;
    }
    SweepParameter p;
    p.key = key;
    for (const auto& v : *arr) {
      std::string literal = set_literal(v), label = plain_text(v);
      if (literal.empty()) {
        problems.add(v.source(), fmt::format("parameters.\"{}\": a value must be a number, string, boolean or array", key));
        continue;
      }
      if (std::find(p.values.begin(), p.values.end(), literal) != p.values.end()) {
        problems.add(v.source(), fmt::format("parameters.\"{}\": the value {} is listed twice", key, literal));
        continue;
      }
      p.values.push_back(std::move(literal));
      p.labels.push_back(std::move(label));
    }
    sweep.parameters.push_back(std::move(p));
  }
}

// The parameter's name in case names: the last part of its key, or the
// whole key (dots as '-') where two parameters end alike.
std::vector<std::string> short_names(const std::vector<SweepParameter>& params) {
  const auto last = [](const std::string& key) { return key.substr(key.rfind('.') + 1); };
  std::vector<std::string> out;
  for (const auto& p : params) {
    const auto alike = std::count_if(params.begin(), params.end(),
                                     [&](const SweepParameter& q) { return last(q.key) == last(p.key); });
    std::string name = alike > 1 ? p.key : last(p.key);
    std::replace(name.begin(), name.end(), '.', '-');
    out.push_back(std::move(name));
  }
  return out;
}

std::string json_cell(const io::JsonValue& summary, const std::string& path) {
  const auto* v = summary.at_path(path);
  if (!v) return "";
  if (auto x = v->as_number()) return fmt::format("{}", *x);
  if (auto s = v->as_string()) return csv_cell(*s);
  return "";
}

}  // namespace

// Appends ",cell" (kept out of operator+ chains, where GCC 12 warns falsely).
void add_cell(std::string& row, const std::string& cell) {
  row += ',';
  row += cell;
}

std::string csv_cell(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

SweepFile read_sweep_file(const fs::path& file, const std::optional<fs::path>& out) {
  const auto root = parse_campaign_file(file);
  CampaignProblems problems;
  SweepFile sweep;
  sweep.common = read_campaign_common(root, file, {"parameters"}, fs::path("runs") / file.stem(), problems);
  if (out) sweep.common.out = *out;
  if (const auto* p = root.get("parameters"); !p) {
    problems.add("parameters: missing; give [parameters] with key.path = [values], e.g. \"capsule.0.G\" = [0.1, 0.2]");
  } else if (const auto* t = p->as_table(); !t || t->empty()) {
    problems.add(p->source(), "parameters: must be a table [parameters] of key.path = [values] (at least one)");
  } else {
    collect_parameters(*t, "", sweep, problems);
  }
  problems.throw_if_any(file);
  return sweep;
}

std::vector<SweepCase> sweep_cases(const SweepFile& sweep) {
  const auto names = short_names(sweep.parameters);
  std::size_t total = 1;
  for (const auto& p : sweep.parameters) total *= p.values.size();
  std::vector<SweepCase> cases;
  CampaignProblems problems;
  // A problem of the base itself is reported once, not once per case.
  try {
    (void)case_fingerprint(sweep.common.base, sweep.common.fixed);
  } catch (const Error& e) {
    problems.add(fmt::format("base {}: {}", sweep.common.base.string(), e.what()));
    problems.throw_if_any(sweep.common.file);
  }
  std::size_t bad = 0;
  for (std::size_t n = 0; n < total; ++n) {
    SweepCase c;
    c.spec.overrides = sweep.common.fixed;
    std::size_t rest = n;
    std::vector<std::size_t> index(sweep.parameters.size());
    for (std::size_t k = sweep.parameters.size(); k-- > 0;) {  // last parameter fastest
      index[k] = rest % sweep.parameters[k].values.size();
      rest /= sweep.parameters[k].values.size();
    }
    for (std::size_t k = 0; k < sweep.parameters.size(); ++k) {
      const auto& p = sweep.parameters[k];
      c.spec.overrides.push_back(p.key + "=" + p.values[index[k]]);
      c.labels.push_back(p.labels[index[k]]);
      if (k) c.spec.name += "__";
      c.spec.name += names[k] + "_" + filesystem_safe(p.labels[index[k]]);
    }
    c.spec.run_dir = sweep.common.out / c.spec.name;
    try {
      c.spec.fingerprint = case_fingerprint(sweep.common.base, c.spec.overrides);
    } catch (const Error& e) {
      // The same bad key fails every case: report the first two in full.
      if (++bad <= 2) problems.add(fmt::format("case {}: {}", c.spec.name, e.what()));
    }
    cases.push_back(std::move(c));
  }
  if (bad > 2) problems.add(fmt::format("... and {} more case(s) with problems", bad - 2));
  problems.throw_if_any(sweep.common.file);
  return cases;
}

std::string sweep_table(const SweepFile& sweep, const std::vector<SweepCase>& cases, const std::vector<CaseOutcome>& outcomes) {
  std::map<std::string, const CaseOutcome*> by_name;
  for (const auto& o : outcomes) by_name[o.spec.name] = &o;
  std::string out = "case";
  for (const auto& p : sweep.parameters) add_cell(out, csv_cell(p.key));
  out += ",status,wall_seconds,regime,mean_theta,swing_amplitude,period,tank_treading_frequency,sequence,changed_at,D,theta,"
         "run_dir\n";
  for (const auto& c : cases) {
    out += csv_cell(c.spec.name);
    for (const auto& l : c.labels) add_cell(out, csv_cell(l));
    io::JsonValue summary;
    const fs::path file = c.spec.run_dir / "summary.json";
    if (fs::exists(file)) {
      try {
        summary = io::read_json_file(file);
      } catch (const IoError&) {
      }
    }
    const auto it = by_name.find(c.spec.name);
    const CaseOutcome* o = it == by_name.end() ? nullptr : it->second;
    std::string status = summary.find("status") && summary.find("status")->as_string()
                             ? *summary.find("status")->as_string() : std::string("pending");
    const auto* fp = summary.find("config_fingerprint");
    if (status != "pending" && !(fp && fp->as_string() == c.spec.fingerprint)) status = "outdated";
    if (o && o->status == CaseStatus::failed) status = "failed";
    const bool current = status == "finished" || status == "failed";
    std::string wall = current ? json_cell(summary, "wall_seconds") : "";
    if (wall.empty() && o && o->status != CaseStatus::reused) wall = fmt::format("{:.3f}", o->wall_seconds);
    add_cell(out, status);
    add_cell(out, wall);
    for (const char* f : {"regime", "mean_theta", "swing_amplitude", "period", "tank_treading_frequency", "sequence", "changed_at"})
      add_cell(out, current ? json_cell(summary, std::string("capsules.0.motion.") + f) : std::string());
    add_cell(out, current ? json_cell(summary, "capsules.0.D") : std::string());
    add_cell(out, current ? json_cell(summary, "capsules.0.theta") : std::string());
    add_cell(out, csv_cell(c.spec.run_dir.string()));
    out += '\n';
  }
  return out;
}

int run_sweep(const SweepOptions& opt) {
  SweepFile sweep = read_sweep_file(opt.file, opt.out);
  if (opt.jobs) sweep.common.jobs = *opt.jobs;
  const auto cases = sweep_cases(sweep);
  std::size_t done_before = 0;
  for (const auto& c : cases) done_before += case_is_finished(c.spec.run_dir, c.spec.fingerprint);
  std::cout << fmt::format("sweep {}: {} case(s) of {} in {}, {} already finished; {} at once{}\n", opt.file.string(),
                           cases.size(), sweep.common.base.string(), sweep.common.out.string(), done_before,
                           sweep.common.jobs,
                           sweep.common.threads ? fmt::format(", {} thread(s) each", *sweep.common.threads) : "");
  if (opt.dry_run) {
    for (const auto& c : cases)
      std::cout << fmt::format("  {} {}\n", case_is_finished(c.spec.run_dir, c.spec.fingerprint) ? "reuse" : "run  ",
                               c.spec.name);
    return 0;
  }
  fs::create_directories(sweep.common.out);
  const fs::path table = sweep.common.out / "sweep.csv";
  const RunnerOptions ro = campaign_runner_options(sweep.common);
  CaseRunner runner(ro);
  std::vector<CaseOutcome> outcomes;
  int first_failure = 0;
  std::size_t count = 0;
  std::vector<CaseSpec> specs;
  for (const auto& c : cases) specs.push_back(c.spec);
  run_all(runner, specs, [&](const CaseOutcome& o) {
    outcomes.push_back(o);
    ++count;
    std::cout << fmt::format("[{}/{}] {}: {}", count, cases.size(), o.spec.name, to_string(o.status));
    if (o.status == CaseStatus::finished) std::cout << fmt::format(" in {:.1f} s", o.wall_seconds);
    if (o.status == CaseStatus::failed) {
      std::cout << fmt::format(" (exit code {}): {}; log {}", o.exit_code, o.message,
                               (ro.log_dir / (o.spec.name + ".log")).string());
      if (!first_failure) first_failure = o.exit_code ? o.exit_code : 1;
    }
    std::cout << std::endl;
    io::write_file_atomic(table, sweep_table(sweep, cases, outcomes));
  });
  io::write_file_atomic(table, sweep_table(sweep, cases, outcomes));
  std::cout << fmt::format("sweep table {}\n", table.string());
  return first_failure;
}

}  // namespace capsflow::app
