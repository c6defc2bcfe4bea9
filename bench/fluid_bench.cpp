// Wall time of the fluid solver's operations, each with the time of the FFTs it must do (its floor),
// measured in the same run on the same buffers:
//   Stokes solve      3 forward + 4 inverse batched x-z transforms (f -> u, v, w, p)
//   NS step           the same 7 transforms (advection, Laplacian and rhs are the extra cost)
//   variable-mu solve (iterations + 2) x 7 transforms (one constant-mu solve per GMRES iteration,
//                     one for the right-hand side, one for the final velocity-pressure pair)
// Counters: ms per operation, floor_ms, ratio = ms / floor_ms, iterations (variable mu).
// Arguments: nx, ny, nz, threads.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <numbers>

#include "capsflow/fluid/navier_stokes.hpp"
#include "capsflow/fluid/stokes.hpp"
#include "capsflow/fluid/viscosity.hpp"

using namespace capsflow::fluid;

namespace {

Grid grid_of(const benchmark::State& st) {
  return Grid(static_cast<int>(st.range(0)), static_cast<int>(st.range(1)), static_cast<int>(st.range(2)), 4.0, 2.0,
              4.0);
}

// A smooth force with all Fourier modes of the box touched a little (timings do not depend on it).
StaggeredVector some_force(const Grid& g) {
  StaggeredVector f(g);
  for (auto* a : {&f.x, &f.y, &f.z})
    for (std::size_t q = 0; q < a->size(); ++q) (*a)[q] = std::sin(0.001 * static_cast<double>(q)) + 0.3;
  return f;
}

template <class F>
double seconds_per_call(F&& f, int reps) {
  f();  // warm
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < reps; ++r) f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / reps;
}

int reps_for(const Grid& g) {
  const double n = static_cast<double>(g.plane()) * g.ny;
  return n <= 300000 ? 20 : (n <= 2.2e6 ? 5 : 2);
}

void report(benchmark::State& st, double total, double floor) {
  const double per = total / static_cast<double>(st.iterations());
  st.counters["ms"] = per * 1e3;
  st.counters["floor_ms"] = floor * 1e3;
  st.counters["ratio"] = per / floor;
}

void BM_StokesSolve(benchmark::State& st) {
  const Grid g = grid_of(st);
  const int threads = static_cast<int>(st.range(3));
  omp_set_num_threads(threads);
  StokesSolver s(g, {0.0, 1.0}, threads, Planning::measure);
  const StaggeredVector f = some_force(g);
  FlowField out(g);
  const double floor = seconds_per_call([&] { s.transforms_only(f, out.u, out.p); }, reps_for(g));
  double total = 0;
  for (auto _ : st) {
    const auto t0 = std::chrono::steady_clock::now();
    s.solve(f, out);
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    benchmark::DoNotOptimize(out.u.x.data());
  }
  report(st, total, floor);
  st.counters["setup_MB"] = static_cast<double>(s.memory_bytes()) / 1e6;
}

void BM_NavierStokesStep(benchmark::State& st) {
  const Grid g = grid_of(st);
  const int threads = static_cast<int>(st.range(3));
  omp_set_num_threads(threads);
  NavierStokes ns(g, 1.0, 0.01, threads, Planning::measure);
  const StaggeredVector f = some_force(g);
  FlowField scratch(g);
  const double floor = seconds_per_call([&] { ns.stokes().transforms_only(f, scratch.u, scratch.p); }, reps_for(g));
  double total = 0;
  for (auto _ : st) {
    const auto t0 = std::chrono::steady_clock::now();
    ns.step(f);
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  report(st, total, floor);
}

void BM_VariableViscositySolve(benchmark::State& st) {
  const Grid g = grid_of(st);
  const int threads = static_cast<int>(st.range(3));
  omp_set_num_threads(threads);
  const double lambda = 5.0;
  // A smooth blob of viscosity lambda in the middle of the box.
  const auto mu = ViscosityField::from_function(g, [&](double x, double y, double z) {
    const double r2 = (x * x + y * y + z * z) / 0.36;
    return 1 + (lambda - 1) * std::exp(-r2 * r2);
  });
  VariableViscositySolver vs(g, 0.0, 1.0, preconditioner_viscosity(mu.min(), mu.max()), {1e-8, 300, 20}, threads,
                             Planning::measure);
  const StaggeredVector f = some_force(g);
  FlowField out(g);
  const double t7 = seconds_per_call([&] { vs.preconditioner().transforms_only(f, out.u, out.p); }, reps_for(g));
  double total = 0;
  int its = 0;
  for (auto _ : st) {
    const auto t0 = std::chrono::steady_clock::now();
    its = vs.solve(mu, f, out).iterations;
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  report(st, total, (its + 2) * t7);
  st.counters["iterations"] = its;
}

void grids(benchmark::internal::Benchmark* b, bool big) {
  for (int t : {1, 2}) {
    b->Args({64, 64, 64, t});
    b->Args({128, 128, 32, t});
    b->Args({128, 128, 128, t});
    if (big) b->Args({192, 192, 192, t});
  }
  b->ArgNames({"nx", "ny", "nz", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();
}

}  // namespace

BENCHMARK(BM_StokesSolve)->Apply([](benchmark::internal::Benchmark* b) { grids(b, true); })->MinTime(0.3);
BENCHMARK(BM_NavierStokesStep)->Apply([](benchmark::internal::Benchmark* b) { grids(b, true); })->MinTime(0.3);
BENCHMARK(BM_VariableViscositySolve)->Apply([](benchmark::internal::Benchmark* b) { grids(b, true); })->Iterations(1);


