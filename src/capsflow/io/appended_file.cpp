#include "capsflow/io/appended_file.hpp"

#include <cerrno>
#include <cstring>

#include "capsflow/core/error.hpp"
#include "capsflow/io/write_check.hpp"

namespace capsflow::io {

AppendedFile::AppendedFile(std::filesystem::path path, bool append)
    : path_(std::move(path)), out_(path_, std::ios::binary | (append ? std::ios::app : std::ios::trunc)) {
  if (!out_) throw WriteError(path_.string(), std::string("cannot open it: ") + std::strerror(errno));
}

AppendedFile& AppendedFile::operator<<(std::string_view text) {
  out_ << text;
  return *this;
}

void AppendedFile::flush() {
  out_.flush();
  check_write(path_, static_cast<bool>(out_));
}

}  // namespace capsflow::io
