// No heap allocation in the time loop (issue #17): a first-touched page costs about 11 us here,
// and allocation inside the step also serialises the threads on the allocator. This binary
// replaces the global operator new and counts its calls over steps taken after a warm-up (the
// first steps size the buffers, the solver's workspaces and the OpenMP pool).
// Catches: a std::vector built per capsule, per step or per contact query; a buffer that is
// cleared and re-filled without keeping its capacity; a per-step copy of a state.
#include <gtest/gtest.h>

#include <atomic>
#include <utility>
#include <cstdlib>
#include <new>

#include "capsflow/config/loader.hpp"
#include "capsflow/sim/simulation.hpp"
#include "small_cases.hpp"

namespace {
std::atomic<long> allocations{0};

void* counted(std::size_t n) {
  ++allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* counted_aligned(std::size_t n, std::align_val_t a) {
  ++allocations;
  const std::size_t align = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(align, (n + align - 1) / align * align)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t n) { return counted(n); }
void* operator new[](std::size_t n) { return counted(n); }
void* operator new(std::size_t n, std::align_val_t a) { return counted_aligned(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_aligned(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

using namespace capsflow;

namespace {

// Allocations during `steps` steps after `warm_up` steps.
long allocations_per_steps(const config::Config& cfg, int warm_up, int steps, int threads = 1) {
  sim::Simulation s(cfg, threads);
  for (int k = 0; k < warm_up; ++k) s.step();
  const long before = allocations.load();
  for (int k = 0; k < steps; ++k) s.step();
  return allocations.load() - before;
}

config::Config builtin(std::vector<std::string> o) { return test_cases::small_builtin(std::move(o)); }

}  // namespace

TEST(Allocation, TheCountReplacementSeesAllocations) {
  // The counter itself: a vector allocates once.
  const long before = allocations.load();
  std::vector<double> v(100);
  EXPECT_EQ(allocations.load() - before, 1);
}

TEST(Allocation, StokesStepsOfOneCapsuleAllocateNothing) {
  EXPECT_EQ(allocations_per_steps(builtin({}), 3, 10), 0);
}

TEST(Allocation, NavierStokesStepsAllocateNothing) {
  EXPECT_EQ(allocations_per_steps(builtin({"flow.Re=0.1"}), 3, 10), 0);
}

TEST(Allocation, ChannelStepsAtAHeldFlowRateAllocateNothing) {
  // Poiseuille flow with the flow-rate correction after every solve, Stokes and Navier-Stokes.
  EXPECT_EQ(allocations_per_steps(builtin({"flow.base=poiseuille", "flow.drive=flow_rate"}), 3, 10), 0);
  EXPECT_EQ(allocations_per_steps(builtin({"flow.base=poiseuille", "flow.drive=flow_rate", "flow.Re=0.1"}), 3, 10), 0);
}

TEST(Allocation, ViscosityContrastStepsAllocateNothing) {
  EXPECT_EQ(allocations_per_steps(builtin({"capsule[0].viscosity_ratio=5.0"}), 3, 10), 0);
}

TEST(Allocation, SuspensionStepsWithContactAllocateNothing) {
  // The 6-cell example (repulsion, separation and volume corrections at work) on its own grid.
  const auto cfg = config::build(config::load_file(CAPSFLOW_SOURCE_DIR "/examples/suspension_small.toml", {"time.t_end=10.0"}));
  EXPECT_EQ(allocations_per_steps(cfg, 5, 20), 0);
  EXPECT_EQ(allocations_per_steps(cfg, 5, 20, 2), 0) << "on 2 threads";
}

TEST(Allocation, VelocityCorrectedStepsAllocateNothing) {
  // Both corrections (ib/velocity_correction.hpp), one capsule and the 6-cell suspension on 2 threads.
  EXPECT_EQ(allocations_per_steps(builtin({"ib.velocity_correction=\"smoothing\""}), 3, 10), 0);
  EXPECT_EQ(allocations_per_steps(builtin({"ib.velocity_correction=\"full\""}), 3, 10), 0);
  const auto cfg = config::build(config::load_file(CAPSFLOW_SOURCE_DIR "/examples/suspension_small.toml",
                                                   {"time.t_end=10.0", "ib.velocity_correction=\"full\""}));
  EXPECT_EQ(allocations_per_steps(cfg, 5, 20, 2), 0) << "on 2 threads";
}
