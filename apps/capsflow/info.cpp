#include <CLI/Version.hpp>
#include <Eigen/Core>
#include <fftw3.h>
#include <fmt/format.h>
#include <hdf5.h>
#include <mpi.h>
#include <omp.h>
#include <toml++/toml.h>

#include "capsflow/config/schema.hpp"
#include "capsflow/core/build_info.hpp"
#include "commands.hpp"
#include "wait_policy.hpp"

namespace capsflow::app {
namespace {

// The MPI library's own version line (callable before MPI_Init), its first line only.
std::string mpi_library() {
  char text[MPI_MAX_LIBRARY_VERSION_STRING];
  int length = 0;
  MPI_Get_library_version(text, &length);
  std::string s(text, static_cast<std::size_t>(length));
  const auto end = s.find_first_of(",\n");
  return s.substr(0, end);
}

}  // namespace

std::string info_text() {
  const auto& b = build_info();
  unsigned h5_major = 0, h5_minor = 0, h5_release = 0;
  H5get_libversion(&h5_major, &h5_minor, &h5_release);
  std::string s;
  s += fmt::format("capsflow        {} (git {})\n", b.version, b.git_revision);
  s += fmt::format("build           {}, {}, C++ {}\n", b.build_type, b.compiler, __cplusplus);
  s += fmt::format("openmp          {} (spec date), {} threads available, {} processors\n", _OPENMP,
                   omp_get_max_threads(), omp_get_num_procs());
  s += fmt::format("openmp waiting  {}\n", wait_policy_in_effect());
  s += fmt::format("fftw            {}\n", fftw_version);
  s += fmt::format("mpi             {}\n", mpi_library());
  s += fmt::format("hdf5            {}.{}.{}\n", h5_major, h5_minor, h5_release);
  s += fmt::format("eigen           {}.{}.{}\n", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION);
  s += fmt::format("toml++          {}.{}.{}\n", TOML_LIB_MAJOR, TOML_LIB_MINOR, TOML_LIB_PATCH);
  s += fmt::format("cli11           {}\n", CLI11_VERSION);
  s += fmt::format("fmt             {}.{}.{}\n", FMT_VERSION / 10000, FMT_VERSION / 100 % 100, FMT_VERSION % 100);
  s += fmt::format("config schema   version {}\n", config::schema_version);
  return s;
}

}  // namespace capsflow::app
