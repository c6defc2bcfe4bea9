#pragma once
// A small RAII layer over the HDF5 C library: create a file, write and read
// 1-D / 2-D datasets of doubles or ints by path ("/capsule_0/points"),
// creating the groups on the way. A failed write is a WriteError naming the
// file and the dataset, a failed read an IoError. Writes go to a temporary
// name, are flushed, closed and checked to open again, and only then renamed
// into place by close(), so a reader never sees a half-written file.
//
// On MPI (issue #16) a file is one shared file written by every rank of a communicator through
// HDF5's MPI-IO driver (parallel HDF5): every rank makes the same calls in the same order; a whole
// dataset is rank 0's data, a dataset of levels (the y-levels of a field, write_levels) each rank's
// own levels, so the file does not depend on the number of ranks. An error on any rank is an error
// on every rank (agreed after each collective stage), so no rank is left waiting in a collective.
#include <mpi.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace capsflow::io {

class H5Writer {
 public:
  explicit H5Writer(std::filesystem::path path);  // creates path + ".tmp-<pid>"
  // Collective on `comm` (MPI_COMM_NULL, or a communicator of one rank: this process alone, as
  // above); the temporary name is rank 0's.
  H5Writer(std::filesystem::path path, MPI_Comm comm);
  ~H5Writer();                                     // abandons the temporary file unless close() succeeded
  H5Writer(const H5Writer&) = delete;
  H5Writer& operator=(const H5Writer&) = delete;

  // rows x cols (cols = 1 for a vector).
  void write(const std::string& dataset, const double* data, std::size_t rows, std::size_t cols);
  void write(const std::string& dataset, const std::int32_t* data, std::size_t rows, std::size_t cols);
  // Any rank, slowest dimension first (C order).
  void write(const std::string& dataset, const double* data, const std::vector<std::size_t>& dims);
  // A dataset of `levels` x `plane` values of which this rank passes levels [first, first + count)
  // (count 0: none). Collective; every rank passes the same levels and plane.
  void write_levels(const std::string& dataset, const double* part, std::size_t levels, std::size_t plane, std::size_t first,
                    std::size_t count);
  // A dataset of `dims` (slowest first) of which this rank passes the indices [first, first + count)
  // along dimension `axis` and all of the others (count 0: none). Collective.
  void write_part(const std::string& dataset, const double* part, const std::vector<std::size_t>& dims, std::size_t axis,
                  std::size_t first, std::size_t count);
  void attribute(const std::string& name, double value);  // on the root group
  void close();                                           // flush, check and rename into place (WriteError)

 private:
  long long group_for(const std::string& dataset);
  void write_selected(const std::string& dataset, const void* data, const std::vector<std::size_t>& dims, std::size_t axis,
                      std::size_t first, std::size_t count, long long mem_type, long long file_type);
  std::filesystem::path path_, tmp_;
  MPI_Comm comm_ = MPI_COMM_NULL;  // a communicator of more than one rank, else null
  long long file_ = -1;
  bool closed_ = false;  // renamed into place
};

struct H5Dataset {
  std::vector<std::size_t> dims;
  std::vector<double> values;  // converted to double
};
H5Dataset read_h5_dataset(const std::filesystem::path& file, const std::string& dataset);

// A file open for reading, by one process or by every rank of a communicator (collective: every
// rank opens the same datasets in the same order, each reading what it needs). IoError on failure.
class H5Reader {
 public:
  H5Reader(const std::filesystem::path& file, MPI_Comm comm = MPI_COMM_NULL);
  ~H5Reader();
  H5Reader(const H5Reader&) = delete;
  H5Reader& operator=(const H5Reader&) = delete;

  std::vector<std::size_t> dims(const std::string& dataset) const;
  H5Dataset read(const std::string& dataset) const;  // the whole dataset
  // Levels [first, first + count) of a dataset of two or more dimensions (count 0: none), as doubles.
  std::vector<double> read_levels(const std::string& dataset, std::size_t first, std::size_t count) const;

 private:
  std::filesystem::path path_;
  long long file_ = -1;
};
bool h5_dataset_exists(const std::filesystem::path& file, const std::string& dataset);

}  // namespace capsflow::io
