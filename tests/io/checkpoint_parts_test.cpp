// Checkpoints as one shared file of every rank's levels (issue #16, parallel HDF5), on 1-4 ranks.
// Catches: a file that depends on the number of ranks that wrote it (its values, its checksum, its
// bytes), a rank reading another rank's levels, a checksum that cannot be computed in parts or
// misses a damaged level, an error seen by one rank only (the others would hang in the next
// collective call: the test's timeout), and format 1 files no longer read.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

#include "capsflow/core/error.hpp"
#include "capsflow/core/mpi_session.hpp"
#include "capsflow/io/checkpoint.hpp"
#include "capsflow/io/hdf5_file.hpp"
#include <unistd.h>

using namespace capsflow;
using namespace capsflow::io;
namespace fs = std::filesystem;

namespace {

constexpr std::size_t plane = 6;
constexpr std::size_t cells = 7;  // levels of "flow_p"; "flow_u_y" has one more (its top y-face)

double value_at(std::size_t level, std::size_t k, double field) { return field + 1.0 / (3.0 + level) + 1e-3 * k; }

// The levels [first, first + count) of a field, flattened.
std::vector<double> levels_of(std::size_t first, std::size_t count, double field) {
  std::vector<double> v;
  for (std::size_t j = first; j < first + count; ++j)
    for (std::size_t k = 0; k < plane; ++k) v.push_back(value_at(j, k, field));
  return v;
}

// A state of two whole arrays and two fields, of which this Checkpoint holds the levels of
// block `q` of `ranks` (blocks of ceil(cells / ranks) cells; the top y-face with the last cell).
Checkpoint state(int q, int ranks) {
  const std::size_t block = (cells + ranks - 1) / ranks;
  const std::size_t first = std::min(cells, block * q), count = std::min(cells, first + block) - first;
  const bool top = count > 0 && first + count == cells;
  Checkpoint c;
  c.fingerprint = "0123456789abcdef";
  c.step = 40;
  c.t = 4.0 / 3.0;
  c.arrays = {{"simulation", {0.1, 2, 3, 4}},
              {"flow_p", levels_of(first, count, 1.0)},
              {"capsule_0_x", {1.0 / 3.0, -2.5e-300, std::nextafter(1.0, 2.0)}},
              {"flow_u_y", levels_of(first, count + (top ? 1 : 0), 2.0)}};
  c.fields = {{"flow_p", plane, cells, first, count}, {"flow_u_y", plane, cells + 1, first, count + (top ? 1 : 0)}};
  return c;
}

std::string bytes_of(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A directory of rank 0's naming, the same on every rank, removed at the end.
struct SharedDir {
  fs::path path;
  SharedDir() {
    std::string name;
    if (mpi_rank(MPI_COMM_WORLD) == 0) {
      path = fs::temp_directory_path() / ("capsflow_parts_" + std::to_string(::getpid()) + "_" +
                                          ::testing::UnitTest::GetInstance()->current_test_info()->name());
      fs::remove_all(path);
      fs::create_directories(path);
      name = path.string();
    }
    long n = static_cast<long>(name.size());
    MPI_Bcast(&n, 1, MPI_LONG, 0, MPI_COMM_WORLD);
    name.resize(static_cast<std::size_t>(n));
    MPI_Bcast(name.data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD);
    path = name;
  }
  ~SharedDir() {
    MPI_Barrier(MPI_COMM_WORLD);
    if (mpi_rank(MPI_COMM_WORLD) == 0) fs::remove_all(path);
  }
};

}  // namespace

// The levels of P ranks make the file, and the checksum, of one process: the same values, the
// same bytes (HDF5's object times are off), whatever P.
TEST(CheckpointParts, TheRanksWriteTheFileOfOneProcess) {
  const SharedDir dir;
  const int rank = mpi_rank(MPI_COMM_WORLD), ranks = mpi_size(MPI_COMM_WORLD);
  const Checkpoint mine = state(rank, ranks), whole = state(0, 1);
  EXPECT_EQ(checkpoint_checksum(mine, MPI_COMM_WORLD), checkpoint_checksum(whole));
  const fs::path shared = write_checkpoint(dir.path / "ranks", mine, 2, MPI_COMM_WORLD);
  if (rank == 0) {
    const fs::path alone = write_checkpoint(dir.path / "one", whole);
    const Checkpoint back = read_checkpoint(shared);
    ASSERT_EQ(back.arrays.size(), whole.arrays.size());
    for (std::size_t a = 0; a < whole.arrays.size(); ++a) {
      EXPECT_EQ(back.arrays[a].first, whole.arrays[a].first);
      const auto& x = back.arrays[a].second;
      const auto& y = whole.arrays[a].second;
      ASSERT_EQ(x.size(), y.size()) << whole.arrays[a].first;
      EXPECT_EQ(std::memcmp(x.data(), y.data(), x.size() * sizeof(double)), 0) << whole.arrays[a].first;
    }
    ASSERT_NE(back.field("flow_u_y"), nullptr);
    EXPECT_EQ(back.field("flow_u_y")->levels, cells + 1);
    EXPECT_EQ(back.field("capsule_0_x"), nullptr);
    EXPECT_TRUE(bytes_of(shared) == bytes_of(alone)) << "the file of " << ranks << " ranks differs from one process's";
  }
}

// Each rank reads its own levels, also of a file written with another split, and the checksum
// of the parts is verified on every rank.
TEST(CheckpointParts, EachRankReadsItsOwnLevels) {
  const SharedDir dir;
  const int rank = mpi_rank(MPI_COMM_WORLD), ranks = mpi_size(MPI_COMM_WORLD);
  fs::path file;
  if (rank == 0) file = write_checkpoint(dir.path, state(0, 1));  // written by one process
  MPI_Barrier(MPI_COMM_WORLD);
  const Checkpoint expected = state(ranks - 1 - rank, ranks);  // the blocks in reverse order
  const LevelChoice reversed = [&](const std::string& name, std::size_t) -> std::optional<LevelRange> {
    const FieldLevels* f = expected.field(name);
    return f ? std::optional<LevelRange>(LevelRange{f->first, f->count}) : std::nullopt;
  };
  const CheckpointRead r = read_latest_checkpoint(dir.path, MPI_COMM_WORLD, reversed);
  EXPECT_EQ(r.checkpoint.step, 40);
  for (const char* name : {"flow_p", "flow_u_y", "capsule_0_x", "simulation"}) {
    const auto& x = r.checkpoint.array(name);
    const auto& y = expected.array(name);
    ASSERT_EQ(x.size(), y.size()) << name << " on rank " << rank;
    EXPECT_EQ(std::memcmp(x.data(), y.data(), x.size() * sizeof(double)), 0) << name << " on rank " << rank;
  }
}

// One changed value in the last level (another rank's than rank 0's when P > 1) is a checksum
// mismatch on every rank, and the older checkpoint is taken instead, by every rank.
TEST(CheckpointParts, ADamagedLevelIsFoundOnEveryRank) {
  const SharedDir dir;
  const int rank = mpi_rank(MPI_COMM_WORLD), ranks = mpi_size(MPI_COMM_WORLD);
  Checkpoint older = state(rank, ranks);
  older.step = 30;
  write_checkpoint(dir.path, older, 2, MPI_COMM_WORLD);
  const fs::path newest = write_checkpoint(dir.path, state(rank, ranks), 2, MPI_COMM_WORLD);
  if (rank == 0) {
    std::fstream f(newest, std::ios::in | std::ios::out | std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(f)), {});
    const double v = value_at(cells, plane - 1, 2.0);  // flow_u_y's top face, last value
    const auto at = bytes.find(std::string(reinterpret_cast<const char*>(&v), sizeof v));
    ASSERT_NE(at, std::string::npos);
    const double w = std::nextafter(v, 10.0);
    f.seekp(static_cast<std::streamoff>(at));
    f.write(reinterpret_cast<const char*>(&w), sizeof w);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  const LevelChoice own = [&](const std::string& name, std::size_t) -> std::optional<LevelRange> {
    const FieldLevels* f = older.field(name);
    return f ? std::optional<LevelRange>(LevelRange{f->first, f->count}) : std::nullopt;
  };
  EXPECT_THROW(read_checkpoint(newest, MPI_COMM_WORLD, own), IoError);
  const CheckpointRead r = read_latest_checkpoint(dir.path, MPI_COMM_WORLD, own);
  EXPECT_EQ(r.checkpoint.step, 30);
  ASSERT_EQ(r.skipped.size(), 1u);
  EXPECT_NE(r.skipped[0].find("checksum mismatch"), std::string::npos) << r.skipped[0];
}

// A file of format 1 (before shared files: every array whole, the checksum over all bytes in
// order) still reads, on every rank whole.
TEST(CheckpointParts, AFileOfFormatOneStillReads) {
  const SharedDir dir;
  Checkpoint old = state(0, 1);
  old.fields.clear();
  const fs::path file = dir.path / "checkpoint" / "step_000000040.h5";
  if (mpi_rank(MPI_COMM_WORLD) == 0) {
    fs::create_directories(file.parent_path());
    const std::uint64_t sum = checkpoint_checksum_v1(old);
    H5Writer h5(file);
    const double header[4] = {40.0, old.t, static_cast<double>(sum >> 32), static_cast<double>(sum & 0xffffffffu)};
    h5.write("/header", header, 4, 1);
    const std::vector<double> fp(old.fingerprint.begin(), old.fingerprint.end());
    h5.write("/fingerprint", fp.data(), fp.size(), 1);
    std::string joined;
    for (const auto& [name, v] : old.arrays) {
      joined += (joined.empty() ? "" : "\n") + name;
      h5.write("/arrays/" + name, v.data(), v.size(), 1);
    }
    const std::vector<double> names(joined.begin(), joined.end());
    h5.write("/names", names.data(), names.size(), 1);
    h5.close();
  }
  MPI_Barrier(MPI_COMM_WORLD);
  const CheckpointRead r = read_latest_checkpoint(dir.path, MPI_COMM_WORLD, [](const std::string&, std::size_t) {
    return std::optional<LevelRange>(LevelRange{0, 1});
  });
  EXPECT_EQ(r.checkpoint.format, 1);
  EXPECT_EQ(r.checkpoint.array("flow_p"), old.array("flow_p"));  // whole: the reader cuts its levels
  EXPECT_EQ(read_checkpoint_header(file).array("flow_u_y"), old.array("flow_u_y"));
}
