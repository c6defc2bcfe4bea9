#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <iostream>

#include "capsflow/config/config.hpp"
#include "capsflow/config/loader.hpp"
#include "capsflow/core/build_info.hpp"
#include "capsflow/core/error.hpp"
#include "capsflow/io/json_writer.hpp"
#include "capsflow/io/run_directory.hpp"
#include "capsflow/io/run_log.hpp"
#include "case_plan.hpp"
#include "commands.hpp"

namespace fs = std::filesystem;

namespace capsflow::app {

namespace {

config::ResolvedConfig load(const std::optional<fs::path>& file, const std::vector<std::string>& overrides) {
  return file ? config::load_file(*file, overrides) : config::builtin_default(overrides);
}

int apply_threads(const std::optional<int>& threads) {
  if (threads) omp_set_num_threads(*threads);
  return omp_get_max_threads();
}

io::JsonObject summary(const std::string& status, const config::Config& cfg, int threads, double wall_seconds) {
  const auto& b = build_info();
  io::JsonObject j;
  j.set("status", status)
      .set("capsflow_version", b.version)
      .set("git_revision", b.git_revision)
      .set("config_fingerprint", cfg.resolved.fingerprint())
      .set("threads", threads)
      .set("steps", std::int64_t{0})
      .set("t", 0.0)
      .set("wall_seconds", wall_seconds)
      .set("capsules", static_cast<std::int64_t>(cfg.capsules.size()));
  return j;
}

}  // namespace

std::string show_config(const std::optional<fs::path>& file, const std::vector<std::string>& overrides) {
  const auto cfg = config::build(load(file, overrides));  // cross-key checks too
  return cfg.resolved.to_toml();
}

int run_case(const RunOptions& opt) {
  const auto wall_start = std::chrono::steady_clock::now();
  const config::Config cfg = config::build(load(opt.config, opt.overrides));
  // Refuse before creating anything, so no empty run directory is left behind.
  if (!opt.dry_run)
    throw UnsupportedError(
        "this build of capsflow sets a case up but cannot step it yet: the coupled capsule-fluid time loop "
        "is not part of it. Run with --dry-run to validate the case and write its run directory and plan.");
  const int threads = apply_threads(opt.threads);
  const fs::path out = opt.out ? *opt.out : io::default_run_path(opt.config ? opt.config->stem().string() : "default");
  const auto dir = io::RunDirectory::create(out, cfg.resolved.to_toml(), opt.force);

  io::RunLog log(dir.file("log.txt"), false);
  const auto& b = build_info();
  log.write(fmt::format("capsflow {} (git {}), {}", b.version, b.git_revision, b.compiler));
  log.write("command: " + opt.command_line);
  log.write(fmt::format("config {} (fingerprint {}), {} OpenMP threads", cfg.resolved.source,
                        cfg.resolved.fingerprint(), threads));
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };
  try {
    const CasePlan plan = make_plan(cfg);
    const std::string text = describe(cfg, plan);
    dir.write_file_atomic("plan.txt", text);
    std::cout << text;
    for (const auto& w : plan.warnings) log.write("warning: " + w);
    log.write(fmt::format("dry run: set-up complete, 0 steps, wall time {:.3f} s", elapsed()));
    dir.write_file_atomic("summary.json", summary("planned", cfg, threads, elapsed()).dump());
    std::cout << fmt::format("run directory {}\n", dir.path().string());
    return 0;
  } catch (const std::exception& e) {
    // Leave a record of the failure in the run directory before reporting it.
    log.write(std::string("failed: ") + e.what());
    dir.write_file_atomic("summary.json", summary("failed", cfg, threads, elapsed()).set("error", e.what()).dump());
    throw;
  }
}

int resume_run(const fs::path& run_dir, const std::vector<std::string>& /*overrides*/) {
  const auto dir = io::RunDirectory::open(run_dir);
  const fs::path ckpt = dir.file("checkpoint");
  std::error_code ec;
  if (!fs::is_directory(ckpt) || fs::is_empty(ckpt, ec))
    throw IoError(fmt::format("'{}' has no checkpoint to resume from ({} is missing or empty); "
                              "this build of capsflow does not write checkpoints yet",
                              run_dir.string(), ckpt.string()));
  throw UnsupportedError("this build of capsflow cannot read checkpoints yet");
}

}  // namespace capsflow::app
