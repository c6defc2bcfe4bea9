cmake_minimum_required(VERSION 3.25)
project(capsflow VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Elastic capsules and red blood cells in wall-bounded shear flow")

option(CAPSFLOW_WERROR "Treat compiler warnings as errors" ON)
option(CAPSFLOW_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CAPSFLOW_TESTS "Build the tests" ON)
option(CAPSFLOW_BENCH "Build the benchmarks (bench/, Google Benchmark)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(PkgConfig REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Parallel HDF5 (Debian's libhdf5-openmpi-dev): checkpoints on MPI are one shared file written by
# every rank (src/capsflow/io/hdf5_file.hpp). A serial HDF5 beside it is passed over.
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "capsflow needs parallel HDF5 (found a serial one: ${HDF5_INCLUDE_DIRS}); "
                      "install libhdf5-openmpi-dev (scripts/install-deps.sh does)")
endif()
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
# MPI (issue #16): OpenMPI. A run without mpirun is one rank (src/capsflow/core/mpi_session.hpp).
# The slab solver exchanges its spectra with MPI_Alltoallv, not FFTW-MPI's transposes
# (src/capsflow/fluid/slab_stokes.hpp says why), so libfftw3_mpi is not linked.
find_package(MPI REQUIRED COMPONENTS CXX)
# FFTW plans are single-threaded: the solvers share the y-levels among their own OpenMP threads
# (src/capsflow/fluid/fft.hpp), so neither libfftw3_omp nor libfftw3_threads is linked.

# Flags shared by every capsflow target (not pushed onto third-party code).
add_library(capsflow_options INTERFACE)
target_compile_options(capsflow_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
if(CAPSFLOW_WERROR)
  target_compile_options(capsflow_options INTERFACE -Werror)
endif()
if(CAPSFLOW_SANITIZE)
  target_compile_options(capsflow_options INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(capsflow_options INTERFACE -fsanitize=address,undefined)
endif()

# Version and git revision, regenerated at every build so `capsflow info`
# never reports a stale revision.
set(CAPSFLOW_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
add_custom_target(capsflow_build_info ALL
  COMMAND ${CMAKE_COMMAND}
          -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
          -DOUTPUT=${CAPSFLOW_GENERATED_DIR}/capsflow/build_info_generated.hpp
          -DVERSION=${PROJECT_VERSION}
          -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          -P ${CMAKE_SOURCE_DIR}/cmake/write_build_info.cmake
  BYPRODUCTS ${CAPSFLOW_GENERATED_DIR}/capsflow/build_info_generated.hpp
  COMMENT "Recording version and git revision")

add_subdirectory(src/capsflow)
add_subdirectory(apps/capsflow)

if(CAPSFLOW_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(CAPSFLOW_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
