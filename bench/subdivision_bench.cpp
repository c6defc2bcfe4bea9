// Subdivision-surface kernels: stencil set-up (once per topology) and the
// per-step evaluation of x and its derivatives at every quadrature point.
// Floor: streaming through the stencil weights once (the evaluation must read
// each of them), measured in the same run; report evaluation / floor.
#include <benchmark/benchmark.h>
#include <omp.h>

#include "capsflow/mesh/geodesic.hpp"
#include "capsflow/subdivision/stencils.hpp"

using namespace capsflow;
using namespace capsflow::subdivision;

namespace {

const mesh::TriMesh& sphere(int level) {
  static const mesh::TriMesh m4 = mesh::geodesic_sphere(mesh::Base::icosahedron, 4);
  static const mesh::TriMesh m5 = mesh::geodesic_sphere(mesh::Base::icosahedron, 5);
  return level == 4 ? m4 : m5;
}

Evaluation mode_of(int i) { return i == 0 ? Evaluation::loop : (i == 1 ? Evaluation::paper : Evaluation::modified_loop); }

// Args: level (4: 5120 elements, 5: 20480), mode (0 loop, 1 paper, 2 modified_loop).
void BM_StencilSetup(benchmark::State& state) {
  const auto& m = sphere(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    SurfaceStencils s(m, mode_of(static_cast<int>(state.range(1))));
    benchmark::DoNotOptimize(s.point_count());
  }
  state.counters["elements"] = static_cast<double>(m.faces.size());
}
BENCHMARK(BM_StencilSetup)->ArgsProduct({{4, 5}, {0, 1, 2}})->Unit(benchmark::kMillisecond);

// Args: level, threads.
void BM_SurfaceEvaluate(benchmark::State& state) {
  const auto& m = sphere(static_cast<int>(state.range(0)));
  omp_set_num_threads(static_cast<int>(state.range(1)));
  const SurfaceStencils s(m, Evaluation::modified_loop);
  std::vector<SurfaceJet> jets(static_cast<std::size_t>(s.point_count()));
  for (auto _ : state) {
    s.evaluate(m.vertices, jets);
    benchmark::DoNotOptimize(jets.data());
  }
  state.SetItemsProcessed(state.iterations() * s.element_count());
}
BENCHMARK(BM_SurfaceEvaluate)->ArgsProduct({{4, 5}, {1, 2}})->Unit(benchmark::kMicrosecond)->UseRealTime();

// The floor: one threaded pass summing all stencil weights.
void BM_StencilStreamFloor(benchmark::State& state) {
  const auto& m = sphere(static_cast<int>(state.range(0)));
  omp_set_num_threads(static_cast<int>(state.range(1)));
  const SurfaceStencils s(m, Evaluation::modified_loop);
  const std::vector<double>& w = s.weights();
  const long n = static_cast<long>(w.size());
  for (auto _ : state) {
    double sum = 0;
#pragma omp parallel for reduction(+ : sum) schedule(static)
    for (long i = 0; i < n; ++i) sum += w[i];
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * s.element_count());
}
BENCHMARK(BM_StencilStreamFloor)->ArgsProduct({{4, 5}, {1, 2}})->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
