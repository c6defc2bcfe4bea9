#include "capsflow/core/error.hpp"

namespace capsflow {

const char* category_name(ErrorCategory c) {
  switch (c) {
    case ErrorCategory::config: return "config error";
    case ErrorCategory::io: return "io error";
    case ErrorCategory::numerical: return "numerical error";
    case ErrorCategory::unsupported: return "not available";
    case ErrorCategory::write: return "write error";
  }
  return "error";
}

}  // namespace capsflow
