// The single-capsule case (the built-in default) as `capsflow run` runs it (BM_CapsflowRun:
// bench/user_run.hpp, the run loop with its outputs and checks), and its parts one after the
// other on the same state (BM_StepParts): membrane forces, spreading, fluid solve, interpolation,
// and the diagnostics of an output step. The floor is the fluid solve's own FFTs (measured in
// the same run by the Stokes solver's transforms_only): `over_floor` = step / floor. Reported per
// step and per unit of dimensionless time (steps of the default time step).
#include <benchmark/benchmark.h>
#include <omp.h>

#include <fmt/format.h>

#include <chrono>

#include "capsflow/config/loader.hpp"
#include "capsflow/ib/marker_transfer.hpp"
#include "user_run.hpp"
#include "capsflow/sim/face_lattices.hpp"
#include "capsflow/sim/simulation.hpp"

using namespace capsflow;

namespace {

// The default case at the benchmark's grid and mesh (args 0 and 1).
config::Config bench_case(const benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), level = static_cast<int>(state.range(1));
  return config::build(config::builtin_default(
      {fmt::format("grid.cells=[{0},{0},{0}]", n), fmt::format("capsule[0].level={}", level), "time.t_end=1000"}));
}

// Args: grid cells per direction (64 or 128), mesh level (4: 5120, 5: 20480), threads.
void BM_CapsflowRun(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(2));
  omp_set_num_threads(threads);
  bench::UserRun run(bench_case(state), threads, "step");
  run.step(3);  // leave the rest state
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) run.step(1);
  const double per_step = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() /
                          static_cast<double>(state.iterations());
  const auto& s = run.simulation();
  // Wall seconds per unit of dimensionless time: elapsed / (iterations * dt).
  state.counters["s_per_unit_time"] = benchmark::Counter(static_cast<double>(state.iterations()) * s.dt(),
                                                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["dt"] = s.dt();
  const double floor = bench::fft_floor_seconds(s.grid(), threads);
  state.counters["fft_floor_ms"] = 1e3 * floor;
  state.counters["over_floor"] = per_step / floor;
}
BENCHMARK(BM_CapsflowRun)->Args({64, 4, 1})->Args({64, 4, 2})->Args({128, 5, 1})->Args({128, 5, 2})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

// The parts, timed one after the other on the same simulation state.
void BM_StepParts(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(2));
  omp_set_num_threads(threads);
  sim::Simulation s(bench_case(state), threads);
  for (int i = 0; i < 3; ++i) s.step();
  sim::Capsule& cap = const_cast<sim::Capsule&>(s.capsules()[0]);
  const fluid::Grid& g = s.grid();
  fluid::StokesSolver stokes(g, {0.0, 1.0}, threads, fluid::Planning::estimate);
  fluid::StaggeredVector f(g), u(g);
  fluid::RealArray p(g.size(fluid::Location::centre));
  fluid::FlowField flow(g);
  ib::Lattice L[3];
  sim::make_face_lattices(g, L);
  ib::MarkerTransfer transfer({L[0], L[1], L[2]}, ib::Kernel::peskin4);
  const std::vector<const std::vector<Vec3>*> x{&cap.x}, F{&cap.F};
  std::vector<std::vector<Vec3>*> U{&cap.U};
  const std::vector<std::string> names{"capsule 0 control point"};
  double t_force = 0, t_spread = 0, t_solve = 0, t_interp = 0, t_diag = 0, t_fft = 0;
  using clock = std::chrono::steady_clock;
  const auto since = [](clock::time_point a) { return std::chrono::duration<double>(clock::now() - a).count(); };
  for (auto _ : state) {
    auto t0 = clock::now();
    cap.forces->compute(cap.x, cap.F);
    t_force += since(t0);
    t0 = clock::now();
    transfer.locate(x, names);
    transfer.spread(F, {f.x.data(), f.y.data() + g.plane(), f.z.data()});
    t_spread += since(t0);
    t0 = clock::now();
    stokes.solve(f, flow);
    t_solve += since(t0);
    t0 = clock::now();
    transfer.interpolate({flow.u.x.data(), flow.u.y.data() + g.plane(), flow.u.z.data()}, U);
    t_interp += since(t0);
    t0 = clock::now();
    benchmark::DoNotOptimize(s.capsule_rows());
    t_diag += since(t0);
    t0 = clock::now();
    stokes.transforms_only(f, u, p);
    t_fft += since(t0);
  }
  const double it = static_cast<double>(state.iterations()) * 1e-3;
  state.counters["forces_ms"] = t_force / it;
  state.counters["spread_ms"] = t_spread / it;
  state.counters["solve_ms"] = t_solve / it;
  state.counters["interp_ms"] = t_interp / it;
  state.counters["diagnostics_ms"] = t_diag / it;
  state.counters["fft_floor_ms"] = t_fft / it;
  state.counters["solve_over_floor"] = t_solve / t_fft;
}
BENCHMARK(BM_StepParts)->Args({64, 4, 1})->Args({64, 4, 2})->Args({128, 5, 1})->Args({128, 5, 2})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace


