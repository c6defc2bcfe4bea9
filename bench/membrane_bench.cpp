// Membrane forces of one capsule: energy + nodal forces per step, against the
// floor of evaluating the surface jets alone (which the forces must do).
// Target (membrane issue): 5120 elements in under 1 ms on one core.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <random>

#include "capsflow/membrane/forces.hpp"
#include "capsflow/mesh/geodesic.hpp"

using namespace capsflow;

namespace {

struct Case {
  mesh::TriMesh mesh;
  std::vector<Vec3> deformed;
};

const Case& sphere(int level) {
  static const auto make = [](int l) {
    Case c{mesh::geodesic_sphere(mesh::Base::icosahedron, l), {}};
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> d(-0.01, 0.01);
    c.deformed = c.mesh.vertices;
    for (auto& p : c.deformed) p = Vec3{1.1 * p.x, 0.95 * p.y, p.z} + Vec3{d(rng), d(rng), d(rng)};
    return c;
  };
  static const Case c4 = make(4), c5 = make(5);
  return level == 4 ? c4 : c5;
}

membrane::MembraneModel model_of(int i) {
  membrane::MembraneModel m;
  if (i == 1) m.law = membrane::Skalak{1.0, 10.0};
  if (i == 2) m.bending = membrane::Helfrich{0.03};
  if (i == 3) m.shell = membrane::ThinShell{1.0, 0.05};
  return m;
}

// Args: level (4: 5120 elements, 5: 20480), model (0 NH, 1 Skalak, 2 NH + Helfrich, 3 thin shell), threads.
void BM_MembraneForces(benchmark::State& state) {
  const Case& c = sphere(static_cast<int>(state.range(0)));
  omp_set_num_threads(static_cast<int>(state.range(2)));
  const subdivision::SurfaceStencils s(c.mesh, subdivision::Evaluation::modified_loop);
  membrane::MembraneForces f(s, static_cast<int>(c.mesh.vertices.size()), c.mesh.vertices, model_of(static_cast<int>(state.range(1))));
  std::vector<Vec3> F(c.mesh.vertices.size());
  for (auto _ : state) benchmark::DoNotOptimize(f.compute(c.deformed, F));
  state.SetItemsProcessed(state.iterations() * s.element_count());
  state.counters["ns_per_element"] =
      benchmark::Counter(static_cast<double>(s.element_count()), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_MembraneForces)->ArgsProduct({{4, 5}, {0, 1, 2, 3}, {1, 2}})->Unit(benchmark::kMicrosecond)->UseRealTime();

// Floor: the surface jets at every quadrature point.
void BM_MembraneFloorJets(benchmark::State& state) {
  const Case& c = sphere(static_cast<int>(state.range(0)));
  omp_set_num_threads(static_cast<int>(state.range(1)));
  const subdivision::SurfaceStencils s(c.mesh, subdivision::Evaluation::modified_loop);
  std::vector<subdivision::SurfaceJet> jets(static_cast<std::size_t>(s.point_count()));
  for (auto _ : state) {
    s.evaluate(c.deformed, jets);
    benchmark::DoNotOptimize(jets.data());
  }
  state.SetItemsProcessed(state.iterations() * s.element_count());
}
BENCHMARK(BM_MembraneFloorJets)->ArgsProduct({{4, 5}, {1, 2}})->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
