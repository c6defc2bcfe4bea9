// Few parallel regions per step (issue #17): with capsflow's passive waiting every region wakes a
// sleeping thread, 65-160 us each on the 2-core VM, more than the work many of them share
// (docs/performance.md, "One region per solve"). This binary counts every region opened in the
// process (it defines libgomp's entry points, below); a region with one thread (an `if` clause that
// is false, or nested inside another region) wakes nobody and is not counted.
// Catches: a loop over capsules that opens a region for a single capsule, a transform that
// threads itself (FFTW's threaded plans open one region per execute), a stage split into
// several regions where one with barriers does, a region added to the step by a new feature.
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <utility>

#include "capsflow/config/loader.hpp"
#include "capsflow/sim/simulation.hpp"
#include "small_cases.hpp"

namespace {
std::atomic<long> regions{0};
void count(unsigned num_threads) {
  if (num_threads != 1 && !omp_in_parallel()) ++regions;
}
}  // namespace

// libgomp's entry points of `#pragma omp parallel` and of the combined `parallel for` with a
// dynamic schedule (GCC 12), defined here: the executable's definitions interpose libgomp's for
// every caller, the libraries linked in and shared libraries too (a threaded FFTW would call
// them from libfftw3_omp), and pass the call on to libgomp's own.
extern "C" {
using Body = void (*)(void*);
using Parallel = void (*)(Body, void*, unsigned, unsigned);
using ParallelLoop = void (*)(Body, void*, unsigned, long, long, long, long, unsigned);
void GOMP_parallel(Body f, void* d, unsigned n, unsigned flags) {
  static const auto real = reinterpret_cast<Parallel>(dlsym(RTLD_NEXT, "GOMP_parallel"));
  count(n);
  real(f, d, n, flags);
}
void GOMP_parallel_loop_nonmonotonic_dynamic(Body f, void* d, unsigned n, long a, long b, long c, long e, unsigned flags) {
  static const auto real = reinterpret_cast<ParallelLoop>(dlsym(RTLD_NEXT, "GOMP_parallel_loop_nonmonotonic_dynamic"));
  count(n);
  real(f, d, n, a, b, c, e, flags);
}
void GOMP_parallel_loop_dynamic(Body f, void* d, unsigned n, long a, long b, long c, long e, unsigned flags) {
  static const auto real = reinterpret_cast<ParallelLoop>(dlsym(RTLD_NEXT, "GOMP_parallel_loop_dynamic"));
  count(n);
  real(f, d, n, a, b, c, e, flags);
}
}

using namespace capsflow;

namespace {

// Regions per step over `steps` steps after a warm-up, on 2 threads.
double regions_per_step(const config::Config& cfg, int steps = 8) {
  sim::Simulation s(cfg, 2);
  for (int k = 0; k < 3; ++k) s.step();
  const long before = regions.load();
  for (int k = 0; k < steps; ++k) s.step();
  return static_cast<double>(regions.load() - before) / steps;
}

config::Config builtin(std::vector<std::string> o) { return test_cases::small_builtin(std::move(o)); }

}  // namespace

TEST(ParallelRegions, TheCounterSeesRegions) {
  const long before = regions.load();
  int sum = 0;
#pragma omp parallel num_threads(2) reduction(+ : sum)
  sum += 1;
#pragma omp parallel for schedule(dynamic) num_threads(2) reduction(+ : sum)
  for (int i = 0; i < 4; ++i) sum += i;
  EXPECT_EQ(regions.load() - before, 2);
  EXPECT_GT(sum, 0);
}

TEST(ParallelRegions, AStokesStepOfOneCapsuleOpensFew) {
  // Membrane forces 1 (surface, gradients, gather), weights + spreading 1, Stokes solve 1
  // (transforms, modes, transforms back), interpolation 1, the volume correction's surface 1:
  // 5 regions, before 2026-12-19 there were 19.
  const double n = regions_per_step(builtin({}));
  EXPECT_LE(n, 5.0) << n << " regions per step";
}

TEST(ParallelRegions, ASuspensionStepOpensAsFewAsOneCapsule) {
  // The 6-cell example: the stages go over capsules (one thread per cell) and then over the grid,
  // so the count does not grow with the number of cells (Navier-Stokes at Re = 0.001, repulsion,
  // separation and volume correction at work): 9 measured on 2026-12-19.
  const auto cfg = config::build(config::load_file(CAPSFLOW_SOURCE_DIR "/examples/suspension_small.toml", {"time.t_end=10.0"}));
  const double n = regions_per_step(cfg);
  EXPECT_LE(n, 9.0) << n << " regions per step";
}
