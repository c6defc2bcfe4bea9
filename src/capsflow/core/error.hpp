#pragma once
// One exception type per category of failure. Each carries a message meant
// for the user (what went wrong, where, what is allowed); `main` prints it and
// exits with the category's code, never with a stack trace or an abort.
#include <stdexcept>
#include <string>

namespace capsflow {

enum class ErrorCategory { config, io, numerical, unsupported, write };

// Process exit codes, documented in docs/user-guide.md. 1 is left for
// unexpected internal errors, CLI11 uses its own codes for usage errors.
constexpr int exit_code(ErrorCategory c) {
  switch (c) {
    case ErrorCategory::config: return 2;
    case ErrorCategory::io: return 3;
    case ErrorCategory::numerical: return 4;
    case ErrorCategory::unsupported: return 5;
    case ErrorCategory::write: return 6;
  }
  return 1;
}

const char* category_name(ErrorCategory c);

class Error : public std::runtime_error {
 public:
  Error(ErrorCategory category, const std::string& message)
      : std::runtime_error(message), category_(category) {}
  ErrorCategory category() const { return category_; }

 private:
  ErrorCategory category_;
};

// Bad configuration: unknown key, wrong type, value out of range, ...
class ConfigError : public Error {
 public:
  explicit ConfigError(const std::string& m) : Error(ErrorCategory::config, m) {}
};

// Files and directories: missing, unreadable, refusing to overwrite, ...
class IoError : public Error {
 public:
  explicit IoError(const std::string& m) : Error(ErrorCategory::io, m) {}
};

// The numerics failed: instability, NaN, a solve that did not converge, ...
class NumericalError : public Error {
 public:
  explicit NumericalError(const std::string& m) : Error(ErrorCategory::numerical, m) {}
};

// A valid request for a capability this build does not have (yet).
class UnsupportedError : public Error {
 public:
  explicit UnsupportedError(const std::string& m) : Error(ErrorCategory::unsupported, m) {}
};

// A file could not be written (disk full, file-size limit, quota, I/O error):
// its own exit code, so that scripts can tell "free space and resume" from a
// bad input. The message names the file; file() gives it to the caller.
class WriteError : public Error {
 public:
  WriteError(const std::string& file, const std::string& why)
      : Error(ErrorCategory::write, "cannot write '" + file + "': " + why), file_(file) {}
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

}  // namespace capsflow
