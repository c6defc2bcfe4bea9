#include "memory_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <string>

#include "capsflow/core/error.hpp"

namespace capsflow::app {

namespace {

// Peak resident bytes per cell, measured (GNU time, 32^3 against 64^3 and
// 48^3, so fixed costs cancel): Stokes 207, Navier-Stokes 300; a viscosity
// ratio adds the GMRES basis, (restart + 4) velocity fields (measured 885 at
// restart 20). Rounded up to 320 for the constant-viscosity part.
constexpr double bytes_per_cell = 320.0;
constexpr double bytes_per_krylov_field = 3 * sizeof(double);

std::optional<double> meminfo_available() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kb = 0;
  std::string unit;
  while (in >> key >> kb >> unit)
    if (key == "MemAvailable:") return kb * 1024.0;
  return std::nullopt;
}

std::optional<double> cgroup_limit() {
  std::ifstream in("/sys/fs/cgroup/memory.max");
  std::string text;
  if (!(in >> text) || text == "max") return std::nullopt;
  return std::stod(text);
}

}  // namespace

double memory_needed(const config::Config& cfg) {
  double cells = 1;
  for (const auto n : cfg.grid.cells) cells *= static_cast<double>(n);
  const bool variable = std::any_of(cfg.capsules.begin(), cfg.capsules.end(), [](const auto& c) { return c.viscosity_ratio != 1.0; });
  const double krylov = variable ? (cfg.solver.krylov_restart + 4) * bytes_per_krylov_field : 0.0;
  // The state after the last output, kept to take an unstable step again (time.on_instability):
  // velocity and pressure, and for Navier-Stokes the advection history.
  const bool retries = !cfg.capsules.empty() && cfg.time.on_instability == config::InstabilityAction::substep;
  const double snapshot = retries ? (cfg.flow.Re > 0 ? 7.0 : 4.0) * sizeof(double) : 0.0;
  return cells * (bytes_per_cell + krylov + snapshot);
}

std::optional<double> memory_available() {
  const auto a = meminfo_available(), b = cgroup_limit();
  if (a && b) return std::min(*a, *b);
  return a ? a : b;
}

std::string format_bytes(double bytes) {
  const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB"};
  int u = 0;
  while (bytes >= 1000.0 && u < 5) {
    bytes /= 1000.0;
    ++u;
  }
  return fmt::format("{:.3g} {}", bytes, units[u]);
}

void check_memory(const config::Config& cfg, double share) {
  const double need = memory_needed(cfg) * share;
  const auto have = memory_available();
  if (!have || need <= *have) return;
  const auto& n = cfg.grid.cells;
  throw ConfigError(fmt::format("grid.cells = [{}, {}, {}] needs at least {} of memory{}, more than the {} available here; "
                                "use fewer cells (grid.cells) or a machine with more memory{}",
                                n[0], n[1], n[2], format_bytes(need), share < 1.0 ? " on this machine's MPI ranks" : "",
                                format_bytes(*have), share < 1.0 ? ", or more machines" : ""));
}

}  // namespace capsflow::app
