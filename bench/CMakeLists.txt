# Benchmarks (Google Benchmark): `make bench` builds and runs them (see docs/performance.md).
add_executable(fluid_bench fluid_bench.cpp)
target_link_libraries(fluid_bench PRIVATE capsflow_fluid capsflow_options benchmark::benchmark)
