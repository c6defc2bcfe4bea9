#pragma once
// A text file written piece by piece and flushed where it must be complete on
// disk (a time series after each output step). Every flush is checked: a
// write that did not reach the file is a WriteError naming it, never a short
// series that the run goes on as if written.
#include <filesystem>
#include <fstream>
#include <string_view>

namespace capsflow::io {

class AppendedFile {
 public:
  // `append`: continue an existing file; otherwise start it empty. WriteError if it cannot be opened.
  AppendedFile(std::filesystem::path path, bool append);
  AppendedFile& operator<<(std::string_view text);
  void flush();  // WriteError unless everything so far reached the file
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::ofstream out_;
};

}  // namespace capsflow::io
