# Benchmarks (Google Benchmark): `make bench` builds and runs them (see docs/performance.md).
add_executable(fluid_bench fluid_bench.cpp)
target_link_libraries(fluid_bench PRIVATE capsflow_fluid capsflow_options benchmark::benchmark)
add_executable(subdivision_bench subdivision_bench.cpp)
target_link_libraries(subdivision_bench PRIVATE capsflow_subdivision capsflow_options benchmark::benchmark OpenMP::OpenMP_CXX)
add_executable(membrane_bench membrane_bench.cpp)
target_link_libraries(membrane_bench PRIVATE capsflow_membrane capsflow_options benchmark::benchmark OpenMP::OpenMP_CXX)
add_executable(step_bench step_bench.cpp)
target_link_libraries(step_bench PRIVATE capsflow_sim capsflow_options benchmark::benchmark OpenMP::OpenMP_CXX fmt::fmt)
