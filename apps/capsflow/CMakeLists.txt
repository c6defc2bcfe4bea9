add_library(capsflow_app STATIC case_plan.cpp run_command.cpp post_analysis.cpp motion_summary.cpp pair_summary.cpp
  case_runner.cpp campaign_file.cpp sweep.cpp bifurcate_bisection.cpp bifurcate.cpp info.cpp surface_command.cpp
  material_command.cpp cli.cpp signals.cpp plots.cpp analyze_command.cpp memory_check.cpp
  wait_policy.cpp mesh_command.cpp launcher.cpp)
target_include_directories(capsflow_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(capsflow_app
  PUBLIC capsflow_config capsflow_io capsflow_membrane capsflow_fluid capsflow_sim capsflow_driver
  PRIVATE capsflow_options CLI11::CLI11 fmt::fmt tomlplusplus::tomlplusplus Eigen3::Eigen
          PkgConfig::FFTW3 hdf5::hdf5 OpenMP::OpenMP_CXX)

add_executable(capsflow main.cpp)
target_link_libraries(capsflow PRIVATE capsflow_app capsflow_options)
# Where `capsflow run` finds tools/plot_timeseries.py (overridable at run time by CAPSFLOW_TOOLS).
target_compile_definitions(capsflow_app PRIVATE CAPSFLOW_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")
