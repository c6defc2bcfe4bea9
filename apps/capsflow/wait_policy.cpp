#include "wait_policy.hpp"

#include <unistd.h>

#include <cstdlib>
#include <cstring>

namespace capsflow::app {
namespace {

// Marks the second start, so that the log can say who chose the policy.
constexpr const char* set_by_capsflow = "CAPSFLOW_SET_WAIT_POLICY";

bool user_chose() { return std::getenv("OMP_WAIT_POLICY") != nullptr || std::getenv("GOMP_SPINCOUNT") != nullptr; }

// Under valgrind the new image would run outside it; leave such runs as they are.
bool under_a_preloaded_tool() {
  const char* p = std::getenv("LD_PRELOAD");
  return p != nullptr && (std::strstr(p, "vgpreload") != nullptr || std::strstr(p, "valgrind") != nullptr);
}

}  // namespace

void wait_passively_unless_told(char** argv) {
  if (user_chose() || under_a_preloaded_tool()) return;
  if (setenv("OMP_WAIT_POLICY", "passive", 1) != 0 || setenv(set_by_capsflow, "1", 1) != 0) return;
  execv("/proc/self/exe", argv);
  // Not possible here (no /proc): run on with libgomp's default and say so.
  unsetenv("OMP_WAIT_POLICY");
  unsetenv(set_by_capsflow);
}

std::string wait_policy_in_effect() {
  const char* policy = std::getenv("OMP_WAIT_POLICY");
  const char* spin = std::getenv("GOMP_SPINCOUNT");
  if (policy != nullptr && std::getenv(set_by_capsflow) != nullptr)
    return std::string(policy) + " (OMP_WAIT_POLICY set by capsflow; OMP_WAIT_POLICY=active to spin)";
  if (policy != nullptr || spin != nullptr) {
    std::string s;
    if (policy != nullptr) s += std::string("OMP_WAIT_POLICY=") + policy;
    if (spin != nullptr) s += std::string(s.empty() ? "" : ", ") + "GOMP_SPINCOUNT=" + spin;
    return s + " (from the environment)";
  }
  return "as the OpenMP runtime's default (spinning first)";
}

}  // namespace capsflow::app
