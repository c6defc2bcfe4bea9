#include "capsflow/io/checkpoint.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>

#include "capsflow/core/agreed_errors.hpp"
#include "capsflow/core/error.hpp"
#include "capsflow/core/mpi_session.hpp"
#include "capsflow/io/hdf5_file.hpp"
#include "capsflow/io/write_check.hpp"

namespace fs = std::filesystem;

namespace capsflow::io {

const std::vector<double>& Checkpoint::array(const std::string& name) const {
  for (const auto& [n, v] : arrays)
    if (n == name) return v;
  throw IoError(fmt::format("checkpoint has no array '{}'", name));
}

const FieldLevels* Checkpoint::field(const std::string& name) const {
  for (const auto& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

namespace {

constexpr std::uint64_t fnv_offset = 14695981039346656037ull;

// 64-bit FNV-1a, continued from `h`.
std::uint64_t fnv1a(std::uint64_t h, const void* data, std::size_t bytes) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

std::uint64_t mix_header(const Checkpoint& c) {
  std::uint64_t h = fnv1a(fnv_offset, c.fingerprint.data(), c.fingerprint.size());
  h = fnv1a(h, &c.step, sizeof c.step);
  return fnv1a(h, &c.t, sizeof c.t);
}

// The digests of a field's levels, in level order: this rank's, and on a communicator every rank's
// gathered (the ranks' ranges, each placed at its first level).
std::vector<std::uint64_t> level_digests(const FieldLevels& f, const std::vector<double>& part, MPI_Comm comm) {
  std::vector<std::uint64_t> mine(f.count);
  for (std::size_t k = 0; k < f.count; ++k) mine[k] = fnv1a(fnv_offset, part.data() + k * f.plane, f.plane * sizeof(double));
  if (comm == MPI_COMM_NULL) return mine;
  const int ranks = mpi_size(comm);
  std::vector<int> counts(static_cast<std::size_t>(ranks)), firsts(static_cast<std::size_t>(ranks));
  const int range[2] = {static_cast<int>(f.first), static_cast<int>(f.count)};
  std::vector<int> all(2 * static_cast<std::size_t>(ranks));
  mpi_check(MPI_Allgather(range, 2, MPI_INT, all.data(), 2, MPI_INT, comm), "MPI_Allgather (checkpoint levels)");
  for (int q = 0; q < ranks; ++q) firsts[q] = all[2 * q], counts[q] = all[2 * q + 1];
  std::vector<std::uint64_t> every(f.levels);
  mpi_check(MPI_Allgatherv(mine.data(), range[1], MPI_UINT64_T, every.data(), counts.data(), firsts.data(), MPI_UINT64_T, comm),
            "MPI_Allgatherv (checkpoint level digests)");
  return every;
}

}  // namespace

std::uint64_t checkpoint_checksum(const Checkpoint& c, MPI_Comm comm) {
  on_every_rank(comm != MPI_COMM_NULL && mpi_size(comm) > 1 ? comm : MPI_COMM_NULL, [&] {  // before the collective digests
    for (const auto& [name, v] : c.arrays)
      if (const FieldLevels* f = c.field(name); f != nullptr && v.size() != f->count * f->plane)
        throw IoError(fmt::format("checkpoint field {} holds {} values, not {} levels of {}", name, v.size(), f->count, f->plane));
  });
  std::uint64_t h = mix_header(c);
  for (const auto& [name, v] : c.arrays) {
    h = fnv1a(h, name.data(), name.size());
    if (const FieldLevels* f = c.field(name)) {
      for (const std::uint64_t d : level_digests(*f, v, comm)) h = fnv1a(h, &d, sizeof d);
    } else {
      const std::uint64_t d = fnv1a(fnv_offset, v.data(), v.size() * sizeof(double));
      h = fnv1a(h, &d, sizeof d);
    }
  }
  return h;
}

std::uint64_t checkpoint_checksum_v1(const Checkpoint& c) {
  std::uint64_t h = mix_header(c);
  for (const auto& [name, v] : c.arrays) {
    h = fnv1a(h, name.data(), name.size());
    h = fnv1a(h, v.data(), v.size() * sizeof(double));
  }
  return h;
}

namespace {

std::vector<fs::path> checkpoint_files(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("step_", 0) == 0 && e.path().extension() == ".h5") files.push_back(e.path());
  }
  return files;
}

// The step in a name we write (step_NNNNNNNNN.h5), -1 for any other name.
long step_in_name(const fs::path& file) {
  const std::string name = file.filename().string();
  if (name.size() != 17 || name.find_first_not_of("0123456789", 5) != 14) return -1;
  return std::stol(name.substr(5, 9));
}

// The header: step, t, the checksum in two 32-bit halves (each exact in a double), and from format 2
// on the format. Anything else is not a header.
struct Header {
  long step = -1;
  double t = 0;
  std::uint64_t sum = 0;
  int format = 1;
};

Header header_of(const std::vector<double>& v) {
  if (v.size() != 4 && !(v.size() == 5 && v[4] == 2.0)) throw IoError("bad header");
  Header h;
  h.step = static_cast<long>(v[0]);
  h.t = v[1];
  h.sum = (static_cast<std::uint64_t>(v[2]) << 32) | static_cast<std::uint64_t>(v[3]);
  h.format = v.size() == 5 ? 2 : 1;
  return h;
}

// The step stored in a file's header, -1 if it has none that reads.
long stored_step(const fs::path& file) {
  try {
    return header_of(read_h5_dataset(file, "/header").values).step;
  } catch (const Error&) {
    return -1;
  }
}

// Deletes the checkpoints we wrote before `step` but the newest `keep` - 1 of
// them (the one of `step` is the keep-th). Other names, and later steps (a
// stray copy, say), are not ours to delete.
void prune_before(const fs::path& dir, long step, int keep) {
  std::vector<std::pair<long, fs::path>> older;
  for (const auto& f : checkpoint_files(dir))
    if (const long s = step_in_name(f); s >= 0 && s < step) older.emplace_back(s, f);
  std::sort(older.begin(), older.end());
  std::error_code ec;
  for (std::size_t i = 0; i + static_cast<std::size_t>(std::max(keep - 1, 0)) < older.size(); ++i) fs::remove(older[i].second, ec);
}

std::vector<double> code_points(const std::string& s) { return {s.begin(), s.end()}; }
std::string from_code_points(const std::vector<double>& v) {
  std::string s;
  for (const double ch : v) s += static_cast<char>(ch);
  return s;
}

std::vector<std::string> split_names(const std::string& joined) {  // names joined by '\n'
  std::vector<std::string> names;
  std::size_t start = 0;
  while (start < joined.size()) {
    const std::size_t end = joined.find('\n', start);
    names.push_back(joined.substr(start, end - start));
    start = end == std::string::npos ? joined.size() : end + 1;
  }
  return names;
}

bool is_root(MPI_Comm comm) { return comm == MPI_COMM_NULL || mpi_rank(comm) == 0; }
MPI_Comm shared(MPI_Comm comm) { return comm != MPI_COMM_NULL && mpi_size(comm) > 1 ? comm : MPI_COMM_NULL; }

// Format 1: every array whole and 1-D, its fields too (which a reader on slabs then cuts to its
// levels itself: they are not known here as fields).
Checkpoint read_format_1(const H5Reader& h5, const Header& head) {
  Checkpoint c;
  c.format = 1;
  c.step = head.step;
  c.t = head.t;
  c.fingerprint = from_code_points(h5.read("/fingerprint").values);
  for (const auto& name : split_names(from_code_points(h5.read("/names").values)))
    c.arrays.emplace_back(name, h5.read("/arrays/" + name).values);
  if (checkpoint_checksum_v1(c) != head.sum) throw IoError("checksum mismatch (damaged file)");
  return c;
}

// Reads a file; `with_fields` false leaves the fields' values out (and the checksum unchecked).
// On a communicator the reading is agreed first (a failure on one rank is one on every rank), then
// the checksum is computed by all together, so every rank accepts or refuses the file alike.
Checkpoint read_file(const fs::path& file, MPI_Comm comm, const LevelChoice& levels, bool with_fields) {
  comm = shared(comm);
  Checkpoint c;
  Header head;
  on_every_rank(comm, [&] {
    const H5Reader h5(file, comm);
    head = header_of(h5.read("/header").values);
    if (head.format == 1) {
      c = read_format_1(h5, head);
      return;
    }
    c.step = head.step;
    c.t = head.t;
    c.fingerprint = from_code_points(h5.read("/fingerprint").values);
    for (const auto& name : split_names(from_code_points(h5.read("/names").values))) {
      const std::string path = "/arrays/" + name;
      const auto dims = h5.dims(path);
      if (dims.size() < 2) {
        c.arrays.emplace_back(name, h5.read(path).values);
        continue;
      }
      FieldLevels f{name, dims[1], dims[0], 0, dims[0]};
      for (std::size_t k = 2; k < dims.size(); ++k) f.plane *= dims[k];
      if (const auto want = levels ? levels(name, f.levels) : std::nullopt) f.first = want->first, f.count = want->count;
      if (!with_fields) f.count = 0;
      c.arrays.emplace_back(name, h5.read_levels(path, f.first, f.count));
      c.fields.push_back(f);
    }
  });
  if (head.format == 2 && with_fields && checkpoint_checksum(c, comm) != head.sum)
    throw IoError("checksum mismatch (damaged file)");
  return c;
}

// Reads a checkpoint just written back: a write that failed unnoticed (a lost
// block on a full disk) must not pass for the good state. A bad one is deleted.
void verify_written(const fs::path& file, const Checkpoint& written, std::uint64_t sum, MPI_Comm comm) {
  std::string why;
  const LevelChoice same = [&](const std::string& name, std::size_t) -> std::optional<LevelRange> {
    if (const FieldLevels* f = written.field(name)) return LevelRange{f->first, f->count};
    return std::nullopt;
  };
  try {
    const Checkpoint back = read_file(file, comm, same, true);  // (its checksum, and the header's, checked)
    if (back.step != written.step || checkpoint_checksum(back, comm) != sum) why = "it reads back with another step or checksum";
  } catch (const Error& e) {
    why = e.what();
  }
  int bad = why.empty() ? 0 : 1;
  if (shared(comm) != MPI_COMM_NULL) mpi_check(MPI_Allreduce(MPI_IN_PLACE, &bad, 1, MPI_INT, MPI_MAX, comm), "MPI_Allreduce (checkpoint read back)");
  on_every_rank(shared(comm), [&] {
    if (bad == 0) return;
    if (is_root(comm)) {
      std::error_code ec;
      fs::remove(file, ec);
    }
    if (!why.empty())
      throw WriteError(file.string(), "it does not read back intact (" + why + "); deleted, the older checkpoints are kept");
  });
}

}  // namespace

Checkpoint read_checkpoint(const fs::path& file, MPI_Comm comm, const LevelChoice& levels) {
  return read_file(file, comm, levels, true);
}

Checkpoint read_checkpoint_header(const fs::path& file) { return read_file(file, MPI_COMM_NULL, {}, false); }

fs::path write_checkpoint(const fs::path& run_dir, const Checkpoint& c, int keep, MPI_Comm comm) {
  comm = shared(comm);
  const fs::path dir = run_dir / "checkpoint";
  on_every_rank(comm, [&] {
    if (!is_root(comm)) return;
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw WriteError(dir.string(), "cannot create the directory: " + ec.message());
  });
  for (const auto& [name, v] : c.arrays)
    if (name.find('\n') != std::string::npos || name.find('/') != std::string::npos)
      throw IoError("checkpoint array names may not contain '/' or newlines");
  const fs::path file = dir / fmt::format("step_{:09d}.h5", c.step);
  std::uint64_t sum = checkpoint_checksum(c, comm);
  // Rank 0's whole arrays are the ones written: its sum is the file's (the ranks' copies are the
  // same bits, but a rank that differed must not make every checkpoint fail its read-back).
  if (comm != MPI_COMM_NULL) mpi_check(MPI_Bcast(&sum, 1, MPI_UINT64_T, 0, comm), "MPI_Bcast (checkpoint checksum)");
  {
    H5Writer h5(file, comm);
    const double header[5] = {static_cast<double>(c.step), c.t, static_cast<double>(sum >> 32),
                              static_cast<double>(sum & 0xffffffffu), 2.0};
    h5.write("/header", header, 5, 1);
    const auto fp = code_points(c.fingerprint);
    h5.write("/fingerprint", fp.data(), fp.size(), 1);
    std::string joined;
    for (const auto& [name, v] : c.arrays) {
      joined += (joined.empty() ? "" : "\n") + name;
      if (const FieldLevels* f = c.field(name)) h5.write_levels("/arrays/" + name, v.data(), f->levels, f->plane, f->first, f->count);
      else h5.write("/arrays/" + name, v.empty() ? nullptr : v.data(), v.size(), 1);
    }
    const auto names = code_points(joined);
    h5.write("/names", names.data(), names.size(), 1);
    h5.close();
  }
  verify_written(file, c, sum, comm);
  on_every_rank(comm, [&] {
    if (!is_root(comm)) return;
    sync_file(file);
    prune_before(dir, c.step, keep);  // only now: the new one is known good
  });
  return file;
}

namespace {

// RUN's checkpoint files newest first by the step stored inside, not by the name (a stray or
// renamed file must not pass for the latest state); those whose header does not read go to `skipped`.
std::vector<fs::path> newest_first(const fs::path& run_dir, std::vector<std::string>& skipped) {
  std::vector<std::pair<long, fs::path>> files;
  for (const auto& f : checkpoint_files(run_dir / "checkpoint")) {
    if (const long step = stored_step(f); step >= 0) files.emplace_back(step, f);
    else skipped.push_back(fmt::format("{}: its header does not read (damaged file)", f.string()));
  }
  std::sort(files.begin(), files.end(), [](const auto& a, const auto& b) { return a > b; });
  std::vector<fs::path> out;
  for (auto& [step, f] : files) out.push_back(std::move(f));
  return out;
}

[[noreturn]] void none_to_resume(const fs::path& run_dir, bool none_listed, const std::vector<std::string>& skipped) {
  std::string why = none_listed && skipped.empty() ? "none was written" : "every file is damaged";
  for (const auto& s : skipped) why += "\n  " + s;
  throw IoError(fmt::format("'{}' has no checkpoint to resume from ({})", run_dir.string(), why));
}

// Rank 0's list of files (and of those passed over) on every rank.
void share_list(MPI_Comm comm, std::vector<fs::path>& files, std::vector<std::string>& skipped) {
  std::string joined;
  if (is_root(comm)) {
    joined = std::to_string(files.size()) + "\n";
    for (const auto& f : files) joined += f.string() + "\n";
    for (const auto& s : skipped) joined += s + "\n";
  }
  long size = static_cast<long>(joined.size());
  mpi_check(MPI_Bcast(&size, 1, MPI_LONG, 0, comm), "MPI_Bcast (checkpoint list)");
  joined.resize(static_cast<std::size_t>(size));
  mpi_check(MPI_Bcast(joined.data(), static_cast<int>(size), MPI_CHAR, 0, comm), "MPI_Bcast (checkpoint list)");
  auto lines = split_names(joined);
  const std::size_t n = std::stoul(lines.at(0));
  files.assign(lines.begin() + 1, lines.begin() + 1 + static_cast<std::ptrdiff_t>(n));
  skipped.assign(lines.begin() + 1 + static_cast<std::ptrdiff_t>(n), lines.end());
}

}  // namespace

CheckpointRead read_latest_checkpoint(const fs::path& run_dir, MPI_Comm comm, const LevelChoice& levels) {
  comm = shared(comm);
  CheckpointRead r;
  std::vector<fs::path> files;
  if (is_root(comm)) files = newest_first(run_dir, r.skipped);
  if (comm != MPI_COMM_NULL) share_list(comm, files, r.skipped);
  for (const auto& file : files) {
    try {
      r.checkpoint = read_checkpoint(file, comm, levels);
      r.file = file;
      return r;
    } catch (const Error& e) {
      r.skipped.push_back(fmt::format("{}: {}", file.string(), e.what()));
    }
  }
  none_to_resume(run_dir, files.empty(), r.skipped);
}

CheckpointRead read_latest_checkpoint_header(const fs::path& run_dir) {
  CheckpointRead r;
  const std::vector<fs::path> files = newest_first(run_dir, r.skipped);
  for (const auto& file : files) {
    try {
      r.checkpoint = read_checkpoint_header(file);
      r.file = file;
      return r;
    } catch (const Error& e) {
      r.skipped.push_back(fmt::format("{}: {}", file.string(), e.what()));
    }
  }
  none_to_resume(run_dir, files.empty(), r.skipped);
}

}  // namespace capsflow::io
