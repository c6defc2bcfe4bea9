#pragma once
// Checkpoint files: the complete state of a run as named arrays of doubles,
// with the step, the time and the configuration fingerprint, in
// RUN/checkpoint/step_NNNNNNNNN.h5. Each file is written under a temporary
// name and renamed, carries a checksum, is read back and its checksum compared
// before it counts (a failed write is a WriteError and the older files stay),
// and only then are all but the newest `keep` files deleted. Reading takes the
// file with the newest step stored inside whose checksum matches, skipping (and
// reporting) damaged ones; a checkpoint of another configuration is refused.
//
// Format 2 (issue #16): the fluid's fields are stored as levels (the y-levels of grid.hpp's
// layout: a dataset of levels x plane values), so that on MPI slabs each rank writes and reads
// its own levels of one shared file (parallel HDF5) and no rank ever holds a whole grid. Its
// checksum can therefore be computed in parts: FNV-1a (64-bit) over the fingerprint, the step,
// the time and, per array, its name and the digests of its rows, where a whole array is one row,
// a field one row per level, and a row's digest is the FNV-1a of its bytes. The file, and its
// checksum, do not depend on the number of ranks that wrote it. Format 1 files (every array
// whole, FNV-1a over all bytes in order) are still read.
#include <mpi.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace capsflow::io {

// An array stored as levels: `plane` values per level, `levels` in the whole array, of which this
// Checkpoint holds [first, first + count) (all of them, unless the ranks of a communicator share it).
struct FieldLevels {
  std::string name;
  std::size_t plane = 0, levels = 0, first = 0, count = 0;
};

struct Checkpoint {
  std::string fingerprint;  // of the configuration the run was started with
  long step = 0;
  double t = 0;
  std::vector<std::pair<std::string, std::vector<double>>> arrays;
  std::vector<FieldLevels> fields;  // the arrays stored as levels; any other array is whole
  int format = 2;                   // of the file it was read from (1: older, every array whole)

  const std::vector<double>& array(const std::string& name) const;  // IoError if missing
  const FieldLevels* field(const std::string& name) const;           // null: a whole array
};

// The checksum of the format described above. Collective on `comm` (the ranks' level digests are
// gathered) unless it is MPI_COMM_NULL; every rank passes the same whole arrays.
std::uint64_t checkpoint_checksum(const Checkpoint& c, MPI_Comm comm = MPI_COMM_NULL);
// Format 1's: FNV-1a over the fingerprint, step, time and every array's name and bytes, in order.
std::uint64_t checkpoint_checksum_v1(const Checkpoint& c);

// Writes RUN/checkpoint/step_<step>.h5 and deletes all but the newest `keep`. On a communicator
// every rank calls it with its own levels of the fields (and the same whole arrays, of which rank
// 0's are written); an error on any rank is thrown on every rank.
std::filesystem::path write_checkpoint(const std::filesystem::path& run_dir, const Checkpoint& c, int keep = 2,
                                       MPI_Comm comm = MPI_COMM_NULL);

// Which levels of a field array (by name and number of levels) this rank reads; nullopt: all.
struct LevelRange {
  std::size_t first = 0, count = 0;
};
using LevelChoice = std::function<std::optional<LevelRange>(const std::string& name, std::size_t levels)>;

// One checkpoint file, its checksum verified; IoError if it does not read or is damaged. On a
// communicator: collective, each rank reading the levels `levels` chooses (a format 1 file is read
// whole by every rank and then cut), the checksum agreed, an error thrown on every rank.
Checkpoint read_checkpoint(const std::filesystem::path& file, MPI_Comm comm = MPI_COMM_NULL, const LevelChoice& levels = {});
// Its header and whole arrays, without the fields' values (format 2) and without checking the
// checksum, which needs them: what a run is resumed with (its time step, its fingerprint) before
// the fields are read in parts. A format 1 file is read whole and checked.
Checkpoint read_checkpoint_header(const std::filesystem::path& file);

struct CheckpointRead {
  Checkpoint checkpoint;
  std::filesystem::path file;
  std::vector<std::string> skipped;  // damaged files passed over, with the reason
};
// The newest intact checkpoint of RUN; IoError if there is none. On a communicator: collective,
// the files in rank 0's order, each read as read_checkpoint(file, comm, levels) reads it.
CheckpointRead read_latest_checkpoint(const std::filesystem::path& run_dir, MPI_Comm comm = MPI_COMM_NULL,
                                      const LevelChoice& levels = {});
// The newest checkpoint of RUN whose header reads (read_checkpoint_header), with the files passed
// over; IoError if there is none.
CheckpointRead read_latest_checkpoint_header(const std::filesystem::path& run_dir);

}  // namespace capsflow::io
