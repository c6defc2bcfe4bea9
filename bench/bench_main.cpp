// main() of the benchmarks that time what `capsflow run` runs: the OpenMP threads wait as they
// wait in `capsflow run` (passively unless OMP_WAIT_POLICY or GOMP_SPINCOUNT says otherwise,
// apps/capsflow/wait_policy.hpp). Without this a benchmark ran with libgomp's spinning default
// and timed the two-thread step up to 40 % faster than users see it (docs/performance.md).
#include <benchmark/benchmark.h>

#include "wait_policy.hpp"

int main(int argc, char** argv) {
  capsflow::app::wait_passively_unless_told(argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("openmp_waiting", capsflow::app::wait_policy_in_effect());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
