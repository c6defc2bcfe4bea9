#include "capsflow/io/hdf5_file.hpp"

#include <fmt/format.h>
#include <hdf5.h>
#include <unistd.h>

#include <system_error>

#include "capsflow/core/agreed_errors.hpp"
#include "capsflow/core/error.hpp"
#include "capsflow/core/mpi_session.hpp"
#include "capsflow/io/write_check.hpp"

namespace capsflow::io {

namespace {

// Before the first HDF5 call: HDF5 prints its own error stack by default, and
// capsflow reports errors itself. And no clean-up at exit: after a close that
// failed (disk full) HDF5 keeps the half-closed file and its clean-up at exit
// dereferences it and crashes (HDF5 1.10, measured: exit 139 instead of the
// WriteError's message and code). capsflow closes every file itself.
void prepare_hdf5() {
  static const bool done = [] {
    H5dont_atexit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what) {
  throw IoError(fmt::format("HDF5 file '{}': {}", file.string(), what));
}

// A failure while writing: the file (its real name) could not be written.
[[noreturn]] void fail_write(const std::filesystem::path& file, const std::string& what) {
  throw WriteError(file.string(), what + " (disk full or file-size limit?)");
}

// HDF5 checks the stored end of file against the real size when it opens a
// file, so a file cut short by a failed write does not open.
// Creation properties without object times: HDF5 stamps every object with its creation and
// modification time by default, so two runs that computed the same numbers wrote files that differ
// in a few bytes. Without the times, equal results give byte-identical files (`cmp` proves a
// restructuring moved nothing, as for the CSV files).
hid_t untimed(hid_t property_class) {
  const hid_t p = H5Pcreate(property_class);
  H5Pset_obj_track_times(p, false);
  return p;
}

// A communicator of more than one rank, else MPI_COMM_NULL: one rank writes and reads alone, with
// HDF5's default driver (and without MPI, which a serial test need not have started).
MPI_Comm shared_by(MPI_Comm comm) { return comm != MPI_COMM_NULL && mpi_size(comm) > 1 ? comm : MPI_COMM_NULL; }

// File access through MPI-IO on a communicator, the default driver else.
hid_t access_for(MPI_Comm comm) {
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  if (comm != MPI_COMM_NULL) H5Pset_fapl_mpio(fapl, comm, MPI_INFO_NULL);
  return fapl;
}

// Rank 0's temporary name for `path`, the same on every rank.
std::filesystem::path temporary_name(const std::filesystem::path& path, MPI_Comm comm) {
  long pid = ::getpid();
  if (comm != MPI_COMM_NULL) mpi_check(MPI_Bcast(&pid, 1, MPI_LONG, 0, comm), "MPI_Bcast (temporary file name)");
  std::filesystem::path tmp = path;
  tmp += fmt::format(".tmp-{}", pid);
  return tmp;
}

bool opens(const std::filesystem::path& file) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return false;
  return H5Fclose(f) >= 0;
}

}  // namespace

H5Writer::H5Writer(std::filesystem::path path) : H5Writer(std::move(path), MPI_COMM_NULL) {}

H5Writer::H5Writer(std::filesystem::path path, MPI_Comm comm) : path_(std::move(path)), comm_(shared_by(comm)) {
  prepare_hdf5();
  tmp_ = temporary_name(path_, comm_);
  const hid_t fcpl = untimed(H5P_FILE_CREATE);  // (the root group's times)
  const hid_t fapl = access_for(comm_);
  file_ = H5Fcreate(tmp_.c_str(), H5F_ACC_TRUNC, fcpl, fapl);
  H5Pclose(fapl);
  H5Pclose(fcpl);
  try {
    on_every_rank(comm_, [&] {
      if (file_ < 0) fail_write(path_, "cannot create the temporary file " + tmp_.filename().string());
    });
  } catch (...) {  // (no destructor runs for a constructor that throws)
    if (file_ >= 0) H5Fclose(file_);
    std::error_code ec;
    if (comm_ == MPI_COMM_NULL || mpi_rank(comm_) == 0) std::filesystem::remove(tmp_, ec);
    throw;
  }
}

H5Writer::~H5Writer() {
  if (file_ >= 0) H5Fclose(file_);  // (on a communicator: every rank is here alike, errors being agreed)
  if (!closed_ && (comm_ == MPI_COMM_NULL || mpi_rank(comm_) == 0)) {
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

long long H5Writer::group_for(const std::string& dataset) {
  // Create every missing group on the path (H5Gcreate fails on existing ones: test first).
  std::size_t pos = 1;
  while ((pos = dataset.find('/', pos)) != std::string::npos) {
    const std::string g = dataset.substr(0, pos);
    if (H5Lexists(file_, g.c_str(), H5P_DEFAULT) <= 0) {
      const hid_t gcpl = untimed(H5P_GROUP_CREATE);
      const hid_t id = H5Gcreate2(file_, g.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT);
      H5Pclose(gcpl);
      if (id < 0) fail_write(path_, "cannot create group " + g);
      H5Gclose(id);
    }
    ++pos;
  }
  return file_;
}

// Writes the indices [first, first + count) along dimension `axis` of a dataset of dims (count =
// dims[axis] for a whole dataset). On a communicator: collective, rank 0's data for a whole dataset,
// each rank's own part for a dataset of parts; a rank with nothing to write selects nothing but
// joins the call.
void H5Writer::write_selected(const std::string& dataset, const void* data, const std::vector<std::size_t>& dims,
                              std::size_t axis, std::size_t first, std::size_t count, long long mem_type, long long file_type) {
  std::vector<hsize_t> size(dims.begin(), dims.end()), start(dims.size(), 0), part(size);
  if (!size.empty()) start.at(axis) = first, part.at(axis) = count;
  hid_t space = -1, set = -1;
  const auto release = [&] {
    if (set >= 0) H5Dclose(set);
    if (space >= 0) H5Sclose(space);
  };
  // The groups and the dataset first, agreed: a rank that could not create them must not leave the
  // others alone in the collective write.
  std::exception_ptr error;
  try {
    const hid_t loc = group_for(dataset);
    space = H5Screate_simple(static_cast<int>(size.size()), size.data(), nullptr);
    const hid_t dcpl = untimed(H5P_DATASET_CREATE);
    // Storage allocated at creation, as parallel HDF5 must, and never filled (every value is written):
    // one process and P ranks then store the same dataset header, and the file does not depend on P.
    H5Pset_alloc_time(dcpl, H5D_ALLOC_TIME_EARLY);
    H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER);
    set = H5Dcreate2(loc, dataset.c_str(), file_type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    H5Pclose(dcpl);
    if (set < 0) fail_write(path_, "cannot create dataset " + dataset);
  } catch (const Error&) {
    error = std::current_exception();
  }
  try {
    rethrow_agreed(comm_, error);
  } catch (...) {
    release();
    throw;
  }
  const bool none = size.empty() ? false : count == 0;
  const hid_t memory = H5Screate_simple(static_cast<int>(part.size()), part.data(), nullptr);
  if (none) H5Sselect_none(memory), H5Sselect_none(space);
  else if (!size.empty()) H5Sselect_hyperslab(space, H5S_SELECT_SET, start.data(), nullptr, part.data(), nullptr);
  const hid_t dxpl = H5Pcreate(H5P_DATASET_XFER);
  if (comm_ != MPI_COMM_NULL) H5Pset_dxpl_mpio(dxpl, H5FD_MPIO_COLLECTIVE);
  const herr_t status = H5Dwrite(set, mem_type, memory, space, dxpl, data);
  H5Pclose(dxpl);
  H5Sclose(memory);
  release();
  on_every_rank(comm_, [&] {
    if (status < 0) fail_write(path_, "cannot write dataset " + dataset);
  });
}

namespace {
std::vector<std::size_t> dims_of(std::size_t rows, std::size_t cols) {
  return cols == 1 ? std::vector<std::size_t>{rows} : std::vector<std::size_t>{rows, cols};
}
}  // namespace

// A whole dataset: rank 0's data on a communicator.
void H5Writer::write(const std::string& dataset, const double* data, std::size_t rows, std::size_t cols) {
  write(dataset, data, dims_of(rows, cols));
}

void H5Writer::write(const std::string& dataset, const double* data, const std::vector<std::size_t>& dims) {
  const bool mine = comm_ == MPI_COMM_NULL || mpi_rank(comm_) == 0;
  write_selected(dataset, data, dims, 0, 0, mine && !dims.empty() ? dims[0] : 0, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE);
}

void H5Writer::write(const std::string& dataset, const std::int32_t* data, std::size_t rows, std::size_t cols) {
  const bool mine = comm_ == MPI_COMM_NULL || mpi_rank(comm_) == 0;
  write_selected(dataset, data, dims_of(rows, cols), 0, 0, mine ? rows : 0, H5T_NATIVE_INT32, H5T_STD_I32LE);
}

void H5Writer::write_levels(const std::string& dataset, const double* part, std::size_t levels, std::size_t plane,
                            std::size_t first, std::size_t count) {
  write_selected(dataset, part, {levels, plane}, 0, first, count, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE);
}

void H5Writer::write_part(const std::string& dataset, const double* part, const std::vector<std::size_t>& dims, std::size_t axis,
                          std::size_t first, std::size_t count) {
  write_selected(dataset, part, dims, axis, first, count, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE);
}

// On a communicator every rank writes the same value (HDF5's rule for attributes), the outcome agreed.
void H5Writer::attribute(const std::string& name, double value) {
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(file_, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t status = attr < 0 ? -1 : H5Awrite(attr, H5T_NATIVE_DOUBLE, &value);
  if (attr >= 0) H5Aclose(attr);
  H5Sclose(space);
  on_every_rank(comm_, [&] {
    if (status < 0) fail_write(path_, "cannot write attribute " + name);
  });
}

void H5Writer::close() {
  // Flush first: HDF5 writes much of a file only then, and a failed flush is
  // the one report of a full disk. The handle is forgotten before anything
  // can throw, so the destructor never closes it a second time.
  // On a communicator the flush and close are collective, the checks and the rename rank 0's.
  const bool flushed = H5Fflush(file_, H5F_SCOPE_GLOBAL) >= 0;
  const bool closed = H5Fclose(file_) >= 0;
  file_ = -1;
  int ok = flushed && closed ? 1 : 0;
  if (comm_ != MPI_COMM_NULL) mpi_check(MPI_Allreduce(MPI_IN_PLACE, &ok, 1, MPI_INT, MPI_MIN, comm_), "MPI_Allreduce (file closed)");
  on_every_rank(comm_, [&] {
    if (comm_ != MPI_COMM_NULL && mpi_rank(comm_) != 0) return;
    check_write(path_, ok == 1, "HDF5 could not flush or close it (disk full or file-size limit?)", tmp_);
    if (!opens(tmp_)) fail_write(path_, "it does not open again after writing (cut short)");
    std::error_code ec;
    std::filesystem::rename(tmp_, path_, ec);
    if (ec) fail_write(path_, "cannot rename the temporary file into place: " + ec.message());
  });
  closed_ = true;
}

bool h5_dataset_exists(const std::filesystem::path& file, const std::string& dataset) {
  prepare_hdf5();
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return false;
  bool ok = true;
  std::size_t pos = 1;
  while (ok) {  // every link on the path must exist
    pos = dataset.find('/', pos);
    const std::string part = pos == std::string::npos ? dataset : dataset.substr(0, pos);
    ok = H5Lexists(f, part.c_str(), H5P_DEFAULT) > 0;
    if (pos == std::string::npos) break;
    ++pos;
  }
  H5Fclose(f);
  return ok;
}

H5Dataset read_h5_dataset(const std::filesystem::path& file, const std::string& dataset) {
  prepare_hdf5();
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) fail(file, "cannot open");
  const hid_t set = H5Dopen2(f, dataset.c_str(), H5P_DEFAULT);
  if (set < 0) {
    H5Fclose(f);
    fail(file, "no dataset " + dataset);
  }
  const hid_t space = H5Dget_space(set);
  const int rank = H5Sget_simple_extent_ndims(space);
  hsize_t dims[8] = {};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  H5Dataset out;
  std::size_t n = 1;
  for (int r = 0; r < rank; ++r) {
    out.dims.push_back(dims[r]);
    n *= dims[r];
  }
  out.values.resize(n);
  const herr_t status = H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.values.data());
  H5Sclose(space);
  H5Dclose(set);
  H5Fclose(f);
  if (status < 0) fail(file, "cannot read dataset " + dataset);
  return out;
}

H5Reader::H5Reader(const std::filesystem::path& file, MPI_Comm comm) : path_(file) {
  prepare_hdf5();
  const MPI_Comm shared = shared_by(comm);
  const hid_t fapl = access_for(shared);
  file_ = H5Fopen(file.c_str(), H5F_ACC_RDONLY, fapl);
  H5Pclose(fapl);
  on_every_rank(shared, [&] {
    if (file_ < 0) fail(path_, "cannot open");
  });
}

H5Reader::~H5Reader() {
  if (file_ >= 0) H5Fclose(file_);
}

namespace {

// An open dataset and its dataspace, closed on every way out.
struct OpenDataset {
  hid_t set = -1, space = -1;
  std::vector<hsize_t> dims;
  OpenDataset(hid_t file, const std::filesystem::path& path, const std::string& dataset) {
    set = H5Dopen2(file, dataset.c_str(), H5P_DEFAULT);
    if (set < 0) fail(path, "no dataset " + dataset);
    space = H5Dget_space(set);
    const int rank = H5Sget_simple_extent_ndims(space);
    if (rank < 0 || rank > 8) fail(path, "dataset " + dataset + " has no simple shape");
    dims.resize(static_cast<std::size_t>(rank));
    H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  }
  ~OpenDataset() {
    if (space >= 0) H5Sclose(space);
    if (set >= 0) H5Dclose(set);
  }
  OpenDataset(const OpenDataset&) = delete;
  OpenDataset& operator=(const OpenDataset&) = delete;
};

}  // namespace

std::vector<std::size_t> H5Reader::dims(const std::string& dataset) const {
  const OpenDataset d(file_, path_, dataset);
  return {d.dims.begin(), d.dims.end()};
}

H5Dataset H5Reader::read(const std::string& dataset) const {
  const OpenDataset d(file_, path_, dataset);
  H5Dataset out;
  std::size_t n = 1;
  for (const hsize_t k : d.dims) out.dims.push_back(k), n *= k;
  out.values.resize(n);
  if (n > 0 && H5Dread(d.set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.values.data()) < 0)
    fail(path_, "cannot read dataset " + dataset);
  return out;
}

std::vector<double> H5Reader::read_levels(const std::string& dataset, std::size_t first, std::size_t count) const {
  const OpenDataset d(file_, path_, dataset);
  if (d.dims.size() < 2) fail(path_, "dataset " + dataset + " is not a field of levels");
  if (first + count > d.dims[0])
    fail(path_, fmt::format("dataset {} has {} levels, not levels {} to {}", dataset, d.dims[0], first, first + count));
  std::vector<hsize_t> start(d.dims.size(), 0), part(d.dims);
  start[0] = first;
  part[0] = count;
  std::size_t n = 1;
  for (const hsize_t k : part) n *= k;
  std::vector<double> values(n);
  if (n == 0) return values;
  const hid_t memory = H5Screate_simple(static_cast<int>(part.size()), part.data(), nullptr);
  H5Sselect_hyperslab(d.space, H5S_SELECT_SET, start.data(), nullptr, part.data(), nullptr);
  const herr_t status = H5Dread(d.set, H5T_NATIVE_DOUBLE, memory, d.space, H5P_DEFAULT, values.data());
  H5Sclose(memory);
  if (status < 0) fail(path_, "cannot read levels of dataset " + dataset);
  return values;
}

}  // namespace capsflow::io
