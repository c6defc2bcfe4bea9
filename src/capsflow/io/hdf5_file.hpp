#pragma once
// A small RAII layer over the HDF5 C library: create a file, write and read
// 1-D / 2-D datasets of doubles or ints by path ("/capsule_0/points"),
// creating the groups on the way. A failed write is a WriteError naming the
// file and the dataset, a failed read an IoError. Writes go to a temporary
// name, are flushed, closed and checked to open again, and only then renamed
// into place by close(), so a reader never sees a half-written file.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace capsflow::io {

class H5Writer {
 public:
  explicit H5Writer(std::filesystem::path path);  // creates path + ".tmp-<pid>"
  ~H5Writer();                                     // abandons the temporary file unless close() succeeded
  H5Writer(const H5Writer&) = delete;
  H5Writer& operator=(const H5Writer&) = delete;

  // rows x cols (cols = 1 for a vector).
  void write(const std::string& dataset, const double* data, std::size_t rows, std::size_t cols);
  void write(const std::string& dataset, const std::int32_t* data, std::size_t rows, std::size_t cols);
  // Any rank, slowest dimension first (C order).
  void write(const std::string& dataset, const double* data, const std::vector<std::size_t>& dims);
  void attribute(const std::string& name, double value);  // on the root group
  void close();                                           // flush, check and rename into place (WriteError)

 private:
  long long group_for(const std::string& dataset);
  std::filesystem::path path_, tmp_;
  long long file_ = -1;
  bool closed_ = false;  // renamed into place
};

struct H5Dataset {
  std::vector<std::size_t> dims;
  std::vector<double> values;  // converted to double
};
H5Dataset read_h5_dataset(const std::filesystem::path& file, const std::string& dataset);
bool h5_dataset_exists(const std::filesystem::path& file, const std::string& dataset);

}  // namespace capsflow::io
