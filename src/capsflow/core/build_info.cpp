#include "capsflow/core/build_info.hpp"

#include "capsflow/build_info_generated.hpp"

namespace capsflow {

namespace {
std::string compiler_string() {
#if defined(__clang__)
  return std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  return std::string("GCC ") + __VERSION__;
#else
  return "unknown compiler";
#endif
}
}  // namespace

const BuildInfo& build_info() {
  static const BuildInfo info{CAPSFLOW_VERSION, CAPSFLOW_GIT_REVISION, CAPSFLOW_BUILD_TYPE,
                              compiler_string()};
  return info;
}

}  // namespace capsflow
