#pragma once
// What this binary is: version, git revision, compiler and build type.
#include <string>

namespace capsflow {

struct BuildInfo {
  std::string version;       // semantic version of the project
  std::string git_revision;  // `git describe --always --dirty` at build time
  std::string build_type;    // CMake build type
  std::string compiler;      // compiler id and version
};

const BuildInfo& build_info();

}  // namespace capsflow
