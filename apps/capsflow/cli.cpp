#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <iostream>
#include <optional>

#include "capsflow/config/config.hpp"
#include "capsflow/config/explain.hpp"
#include "capsflow/core/build_info.hpp"
#include "capsflow/core/error.hpp"
#include "bifurcate.hpp"
#include "launcher.hpp"
#include "analyze_command.hpp"
#include "mesh_command.hpp"
#include "commands.hpp"
#include "material_command.hpp"
#include "surface_command.hpp"
#include "sweep.hpp"

namespace fs = std::filesystem;

namespace capsflow::app {

namespace {

// The spellings of a configuration enum, for a command-line choice.
template <class E, std::size_t N>
std::vector<std::string> names_of(const std::array<config::EnumName<E>, N>& table) {
  std::vector<std::string> names;
  for (const auto& e : table) names.emplace_back(e.name);
  return names;
}

std::string joined_command_line(int argc, const char* const* argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(argv[i]);
  return s;
}

// --set may be repeated; each takes exactly one key.path=value.
CLI::Option* add_set_option(CLI::App* cmd, std::vector<std::string>& target) {
  return cmd
      ->add_option("-s,--set", target,
                   "Override one key: section.key=value or capsule[i].key=value (repeatable)")
      ->type_name("KEY=VALUE")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

// `capsflow analyze RUN_DIR`: the diffusion of a suspension (analyze_command.hpp).
CLI::App* add_analyze_command(CLI::App& app, AnalyzeOptions& opt, std::vector<double>& window) {
  auto* cmd = app.add_subcommand("analyze", "Hydrodynamic diffusion of a suspension run: sigma^2(t), alpha, D (docs/suspension.md)");
  cmd->add_option("RUN_DIR", opt.run_dir, "Run directory (reads capsules.csv and config.toml)")->required();
  cmd->add_option("--reference-time", opt.reference_time, "Reference time t_ref of the displacements [1/shear rate]")
      ->capture_default_str();
  cmd->add_option("--window", window, "Lag window of the fits, two numbers A B with 0 <= A < B (default: 100 1000)")
      ->expected(2);
  cmd->add_option("--bootstrap", opt.bootstrap, "Bootstrap resamples for the 95 % intervals")
      ->check(CLI::Range(10, 100000))->capture_default_str();
  return cmd;
}

int run_analyze(AnalyzeOptions opt, const std::vector<double>& window) {
  if (!window.empty()) {
    if (!(window[0] >= 0 && window[1] > window[0]))
      throw ConfigError(fmt::format("--window {} {}: needs 0 <= A < B", window[0], window[1]));
    opt.window = std::make_pair(window[0], window[1]);
  }
  std::cout << analyze_run(opt);
  return 0;
}

// CLI11 says only "argument was not expected" for a mistyped command; name
// it and the commands there are.
std::optional<std::string> unknown_command(const CLI::App& app, int argc, const char* const* argv) {
  if (argc < 2 || argv[1][0] == '-') return std::nullopt;
  std::string names;
  for (const auto* sub : app.get_subcommands({})) {
    if (sub->get_name() == argv[1]) return std::nullopt;
    names += (names.empty() ? "" : ", ") + sub->get_name();
  }
  return fmt::format("capsflow: unknown command '{}'; the commands are {} (capsflow --help)", argv[1], names);
}

int dispatch(int argc, const char* const* argv) {
  CLI::App app{"capsflow: elastic capsules and red blood cells in wall-bounded shear flow"};
  app.set_version_flag("--version", fmt::format("capsflow {} (git {})", build_info().version, build_info().git_revision));
  app.require_subcommand(1);

  RunOptions run_opt;
  std::string config_file, out_dir;
  auto* run = app.add_subcommand("run", "Run a case (the built-in default case when CONFIG is not given)");
  run->add_option("CONFIG", config_file, "Configuration file (TOML)")->type_name("CONFIG.toml");
  run->add_option("-o,--out", out_dir, "Run directory to create (default: runs/<config name>-<UTC time>)");
  add_set_option(run, run_opt.overrides);
  run->add_option("-t,--threads", run_opt.threads, "OpenMP threads (default: OMP_NUM_THREADS or all cores)")
      ->check(CLI::Range(1, 4096));
  run->add_flag("-f,--force", run_opt.force, "Replace an existing run directory of the same name");
  bool no_plots = false;
  run->add_flag("--no-plots", no_plots, "Do not draw RUN/plots/ at the end");
  std::string from;
  run->add_option("--from", from,
                  "Start from the state of another run: a checkpoint file or a run directory (its newest checkpoint); "
                  "the configuration may change its time step, corrections, contact and output settings")
      ->type_name("CHECKPOINT|RUN_DIR");
  run->add_flag("-n,--dry-run", run_opt.dry_run,
                "Validate, create the run directory and report the plan; do not step");

  std::string resume_dir;
  std::vector<std::string> resume_sets;
  auto* resume = app.add_subcommand("resume", "Continue a run from its latest checkpoint");
  resume->add_option("RUN_DIR", resume_dir, "Run directory")->required();
  add_set_option(resume, resume_sets)->description("Extend the run: --set time.t_end=T (nothing else may change)");
  std::optional<int> resume_threads;
  resume->add_flag("--no-plots", no_plots, "Do not draw RUN/plots/ at the end");
  resume->add_option("-t,--threads", resume_threads, "OpenMP threads (the same count as before gives bitwise the same run)")
      ->check(CLI::Range(1, 4096));

  app.add_subcommand("info", "Version, git revision, compiler, libraries, threads");

  SweepOptions sweep_opt;
  std::string sweep_file, sweep_out;
  auto* sweep = app.add_subcommand(
      "sweep", "Run the grid of cases of a sweep file, several at once, resumable; writes ROOT/sweep.csv (docs/campaigns.md)");
  sweep->add_option("SWEEP", sweep_file, "Sweep file (TOML): base, out, jobs, threads, set, [parameters]")
      ->type_name("SWEEP.toml")->required();
  sweep->add_option("-o,--out", sweep_out, "Output root (replaces the file's `out`)");
  sweep->add_option("-j,--jobs", sweep_opt.jobs, "Concurrent runs (replaces the file's `jobs`)")->check(CLI::Range(1, 4096));
  sweep->add_flag("-n,--dry-run", sweep_opt.dry_run, "Validate every case and list what would run or be reused");

  BifurcateOptions bif_opt;
  std::string bif_file, bif_out;
  auto* bifurcate = app.add_subcommand(
      "bifurcate", "Bisect the initial offset y0 of a capsule pair for the reversing/crossing threshold y0c; "
                   "writes ROOT/bifurcation.csv (docs/campaigns.md)");
  bifurcate->add_option("BIF", bif_file, "Bifurcation file (TOML): base, out, jobs, threads, set, y_low, y_high, "
                                         "tolerance, heights, G, reversing_outcomes, crossing_outcomes, "
                                         "max_evaluations, t_end_factor")
      ->type_name("BIF.toml")->required();
  bifurcate->add_option("-o,--out", bif_out, "Output root (replaces the file's `out`)");
  bifurcate->add_option("-j,--jobs", bif_opt.jobs, "Concurrent runs (replaces the file's `jobs`)")->check(CLI::Range(1, 4096));
  bifurcate->add_flag("-n,--dry-run", bif_opt.dry_run, "Validate and list the first evaluations (both ends of the bracket)");

  SurfaceOptions surf;
  bool surf_json = false;
  auto* surface = app.add_subcommand("surface", "Build a capsule surface and report its limit-surface geometry");
  // The choices are the configuration's (config/config.hpp), so the two cannot drift apart.
  surface->add_option("--shape", surf.shape, "sphere, ellipsoid or biconcave (Evans-Fung)")
      ->check(CLI::IsMember(names_of(config::shape_names)))->capture_default_str();
  surface->add_option("--base", surf.base, "Base polyhedron")->check(CLI::IsMember(names_of(config::base_names)))->capture_default_str();
  surface->add_option("--level", surf.level, "Refinements of the base polyhedron")->check(CLI::Range(0, 8))->capture_default_str();
  surface->add_option("--scheme", surf.scheme, "loop, paper or modified_loop")
      ->check(CLI::IsMember(names_of(config::scheme_names)))->capture_default_str();
  surface->add_option("--quadrature", surf.quadrature, "barycentre, three_point or six_point")
      ->check(CLI::IsMember(names_of(config::quadrature_names)))->capture_default_str();
  surface->add_option("--placement", surf.placement, "Vertex placement: central or recursive")
      ->check(CLI::IsMember({"central", "recursive"}))->capture_default_str();
  surface->add_option("--radius", surf.radius, "Radius (sphere), scale (ellipsoid) or rim radius R0 (biconcave), in a")
      ->check(CLI::PositiveNumber)->capture_default_str();
  // std::array<double, 3> already takes three values; expected(3) would ask for three arrays.
  surface->add_option("--axes", surf.axes, "Ellipsoid semi-axes a,b,c (times --radius)")->delimiter(',');
  surface->add_option("--mesh", surf.mesh_file, "Closed genus-0 OFF or OBJ mesh instead of a generated shape");
  surface->add_flag("--json", surf_json, "Print JSON");

  MaterialOptions mat;
  bool mat_json = false;
  auto* material = app.add_subcommand("material", "Material tester: tensions of a law, or the inflation pressure of a sphere");
  material->add_option("--law", mat.law, fmt::format("{} (membrane/law_choice.hpp)", fmt::join(law_choice_names(), ", ")))
      ->check(CLI::IsMember(law_choice_names()))->capture_default_str();
  material->add_option("--C", mat.C, "Skalak area-dilation parameter")->check(CLI::PositiveNumber)->capture_default_str();
  material->add_option("--test", mat.test, "uniaxial, equibiaxial or inflation")
      ->check(CLI::IsMember({"uniaxial", "equibiaxial", "inflation"}))->capture_default_str();
  material->add_option("--stretch", mat.stretch, "Principal stretch (uniaxial), or the stretch of both directions")
      ->check(CLI::PositiveNumber)->capture_default_str();
  material->add_option("--thickness", mat.thickness, "shell: thickness h in a")->check(CLI::PositiveNumber)->capture_default_str();
  material->add_option("--level", mat.level, "inflation: icosahedral mesh level")->check(CLI::Range(1, 6))->capture_default_str();
  material->add_flag("--json", mat_json, "Print JSON");

  auto* cfg = app.add_subcommand("config", "Inspect the configuration schema and resolved configurations");
  cfg->require_subcommand(1);
  std::string format = "text";
  auto* explain = cfg->add_subcommand("explain", "Every key with type, default, allowed values, unit and meaning");
  explain->add_option("--format", format, "text or markdown")->check(CLI::IsMember({"text", "markdown"}));
  std::string show_file;
  std::vector<std::string> show_sets;
  auto* show = cfg->add_subcommand("show", "Validate a configuration and print it resolved (defaults filled in)");
  show->add_option("CONFIG", show_file, "Configuration file (default: the built-in default case)");
  add_set_option(show, show_sets);

  AnalyzeOptions analyze_opt;
  std::vector<double> analyze_window;
  auto* analyze = add_analyze_command(app, analyze_opt, analyze_window);
  std::string mesh_source;
  auto* mesh = app.add_subcommand("mesh", "Mesh health of every capsule in a checkpoint: smallest angles of the control and limit-point triangles");
  mesh->add_option("RUN_DIR|CHECKPOINT", mesh_source, "Run directory (its newest intact checkpoint) or a checkpoint file in RUN/checkpoint/")
      ->required();

  if (const auto unknown = unknown_command(app, argc, argv)) {
    std::cerr << *unknown << '\n';
    return static_cast<int>(CLI::ExitCodes::ExtrasError);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  if (run->parsed()) {
    if (!config_file.empty()) run_opt.config = fs::path(config_file);
    if (run->count("--out") > 0 && out_dir.empty())
      throw ConfigError("--out '': the run directory name is empty; name a directory, or leave --out out for "
                        "runs/<config name>-<UTC time>");
    if (!out_dir.empty()) run_opt.out = fs::path(out_dir);
    if (run->count("--from") > 0) {
      if (from.empty()) throw ConfigError("--from '': name a checkpoint file or a run directory to branch from");
      run_opt.from = fs::path(from);
    }
    run_opt.command_line = joined_command_line(argc, argv);
    run_opt.plots = !no_plots;
    return run_case(run_opt);
  }
  if (resume->parsed()) return resume_run(resume_dir, resume_sets, resume_threads, !no_plots);
  if (sweep->parsed()) {
    sweep_opt.file = sweep_file;
    if (!sweep_out.empty()) sweep_opt.out = fs::path(sweep_out);
    return run_sweep(sweep_opt);
  }
  if (bifurcate->parsed()) {
    bif_opt.file = bif_file;
    if (!bif_out.empty()) bif_opt.out = fs::path(bif_out);
    return run_bifurcate(bif_opt);
  }
  if (analyze->parsed()) return run_analyze(analyze_opt, analyze_window);
  if (mesh->parsed()) {
    std::cout << mesh_health_report(mesh_source);
    return 0;
  }
  if (material->parsed()) {
    std::cout << format_material(mat, material_test(mat), mat_json);
    return 0;
  }
  if (surface->parsed()) {
    std::cout << format_surface(surf, surface_report(surf), surf_json);
    return 0;
  }
  if (app.got_subcommand("info")) {
    std::cout << info_text();
    return 0;
  }
  if (explain->parsed()) {
    std::cout << (format == "markdown" ? config::explain_markdown() : config::explain_text());
    return 0;
  }
  if (show->parsed()) {
    std::cout << show_config(show_file.empty() ? std::nullopt : std::optional<fs::path>(show_file), show_sets);
    return 0;
  }
  return 0;
}

}  // namespace

int main_cli(int argc, const char* const* argv) {
  try {
    if (ranks_from_launcher() > 1) return run_on_ranks(argc, argv, dispatch);
    return dispatch(argc, argv);
  } catch (const Error& e) {
    std::cerr << "capsflow: " << category_name(e.category()) << ": " << e.what() << '\n';
    return exit_code(e.category());
  } catch (const std::exception& e) {
    std::cerr << "capsflow: internal error: " << e.what() << "\n(this is a bug in capsflow; please report it)\n";
    return 1;
  }
}

}  // namespace capsflow::app
