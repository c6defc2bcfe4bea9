// The 74-cell suspension (examples/suspension_rbc30.toml: 16 x 4 x 16 box, 128 x 32 x 128 grid,
// biconcave Skalak cells, Re = 0.001, contact repulsion, separation, volume correction) as
// `capsflow run` runs it (bench/user_run.hpp: the run loop with its outputs and contact checks at
// the example's cadence), against the number of cells (1, 8, 32, 74, packed by [suspension] as
// the example does) and the cells' mesh (level 2: 320 elements, the example's; 3: 1280). Reported
// per step, per unit of shear-rate time (the automatic step, 1/64 here), per cell, and over the
// floor of the fluid solve's 7 transforms measured in the same run. The first steps are from the
// packed start, before cells touch: the contact work of a dense run at γ̇t ~ 100 is larger.
// Args: cells, threads, subdivision level of the cells' control mesh.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <fmt/format.h>

#include <chrono>

#include "capsflow/config/loader.hpp"
#include "user_run.hpp"

using namespace capsflow;

namespace {

config::Config suspension_case(int cells, int level) {
  return config::build(config::load_file(CAPSFLOW_SOURCE_DIR "/examples/suspension_rbc30.toml",
                                         {fmt::format("suspension.count={}", cells), fmt::format("capsule[0].level={}", level)}));
}

void BM_SuspensionRun(benchmark::State& state) {
  const int cells = static_cast<int>(state.range(0)), threads = static_cast<int>(state.range(1));
  const int level = static_cast<int>(state.range(2));
  omp_set_num_threads(threads);
  bench::UserRun run(suspension_case(cells, level), threads, "suspension");
  run.step(1);  // leave the first (Euler) step
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) run.step(1);
  const double per_step = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() /
                          static_cast<double>(state.iterations());
  const auto& s = run.simulation();
  state.counters["s_per_unit_time"] = benchmark::Counter(static_cast<double>(state.iterations()) * s.dt(),
                                                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["ms_per_cell"] = benchmark::Counter(static_cast<double>(state.iterations()) * cells / 1000.0,
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["dt"] = s.dt();
  const double floor = bench::fft_floor_seconds(s.grid(), threads);
  state.counters["fft_floor_ms"] = 1e3 * floor;
  state.counters["over_floor"] = per_step / floor;
}
BENCHMARK(BM_SuspensionRun)
    ->ArgsProduct({{1, 8, 32, 74}, {1, 2}, {2, 3}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

}  // namespace


