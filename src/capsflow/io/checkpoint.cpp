#include "capsflow/io/checkpoint.hpp"

#include <fmt/format.h>
#include <hdf5.h>

#include <algorithm>
#include <cstring>

#include "capsflow/core/error.hpp"
#include "capsflow/io/hdf5_file.hpp"
#include "capsflow/io/write_check.hpp"

namespace fs = std::filesystem;

namespace capsflow::io {

const std::vector<double>& Checkpoint::array(const std::string& name) const {
  for (const auto& [n, v] : arrays)
    if (n == name) return v;
  throw IoError(fmt::format("checkpoint has no array '{}'", name));
}

std::uint64_t checkpoint_checksum(const Checkpoint& c) {
  std::uint64_t h = 14695981039346656037ull;
  const auto mix = [&h](const void* data, std::size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ull;
  };
  mix(c.fingerprint.data(), c.fingerprint.size());
  mix(&c.step, sizeof c.step);
  mix(&c.t, sizeof c.t);
  for (const auto& [name, v] : c.arrays) {
    mix(name.data(), name.size());
    mix(v.data(), v.size() * sizeof(double));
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

// The step stored in a file's header, -1 if it has none that reads.
long stored_step(const fs::path& file) {
  try {
    const auto header = read_h5_dataset(file, "/header");
    return header.values.size() == 4 ? static_cast<long>(header.values[0]) : -1;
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

// Reads a checkpoint just written back: a write that failed unnoticed (a lost
// block on a full disk) must not pass for the good state. A bad one is deleted.
void verify_written(const fs::path& file, long step, std::uint64_t sum) {
  std::string why;
  try {
    const Checkpoint back = read_checkpoint(file);
    if (back.step != step || checkpoint_checksum(back) != sum) why = "it reads back with another step or checksum";
  } catch (const Error& e) {
    why = e.what();
  }
  if (why.empty()) return;
  std::error_code ec;
  fs::remove(file, ec);
  throw WriteError(file.string(), "it does not read back intact (" + why + "); deleted, the older checkpoints are kept");
}

}  // namespace

// The header values are stored as datasets of doubles (the checksum split into two 32-bit halves,
// each exact in a double); the fingerprint as its 16 hex digits' code points.
Checkpoint read_checkpoint(const fs::path& file) {
  Checkpoint c;
  const auto header = read_h5_dataset(file, "/header");
  if (header.values.size() != 4) throw IoError("bad header");
  c.step = static_cast<long>(header.values[0]);
  c.t = header.values[1];
  const std::uint64_t stored = (static_cast<std::uint64_t>(header.values[2]) << 32) | static_cast<std::uint64_t>(header.values[3]);
  for (double ch : read_h5_dataset(file, "/fingerprint").values) c.fingerprint += static_cast<char>(ch);
  const auto names = read_h5_dataset(file, "/names").values;  // names joined by '\n', as code points
  std::string joined;
  for (double ch : names) joined += static_cast<char>(ch);
  std::size_t start = 0;
  while (start < joined.size()) {
    const std::size_t end = joined.find('\n', start);
    const std::string name = joined.substr(start, end - start);
    c.arrays.emplace_back(name, read_h5_dataset(file, "/arrays/" + name).values);
    start = end == std::string::npos ? joined.size() : end + 1;
  }
  if (checkpoint_checksum(c) != stored) throw IoError("checksum mismatch (damaged file)");
  return c;
}

fs::path write_checkpoint(const fs::path& run_dir, const Checkpoint& c, int keep) {
  const fs::path dir = run_dir / "checkpoint";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw WriteError(dir.string(), "cannot create the directory: " + ec.message());
  const fs::path file = dir / fmt::format("step_{:09d}.h5", c.step);
  const std::uint64_t sum = checkpoint_checksum(c);
  H5Writer h5(file);
  const double header[4] = {static_cast<double>(c.step), c.t, static_cast<double>(sum >> 32),
                            static_cast<double>(sum & 0xffffffffu)};
  h5.write("/header", header, 4, 1);
  const auto fp = code_points(c.fingerprint);
  h5.write("/fingerprint", fp.data(), fp.size(), 1);
  std::string joined;
  for (const auto& [name, v] : c.arrays) {
    if (name.find('\n') != std::string::npos || name.find('/') != std::string::npos)
      throw IoError("checkpoint array names may not contain '/' or newlines");
    joined += (joined.empty() ? "" : "\n") + name;
    h5.write("/arrays/" + name, v.empty() ? nullptr : v.data(), v.size(), 1);
  }
  const auto names = code_points(joined);
  h5.write("/names", names.data(), names.size(), 1);
  h5.close();
  verify_written(file, c.step, sum);
  sync_file(file);
  prune_before(dir, c.step, keep);  // only now: the new one is known good
  return file;
}

CheckpointRead read_latest_checkpoint(const fs::path& run_dir) {
  // Newest by the step stored inside, not by the name: a stray or renamed
  // file must not pass for the latest state.
  CheckpointRead r;
  std::vector<std::pair<long, fs::path>> files;
  for (const auto& f : checkpoint_files(run_dir / "checkpoint")) {
    if (const long step = stored_step(f); step >= 0) files.emplace_back(step, f);
    else r.skipped.push_back(fmt::format("{}: its header does not read (damaged file)", f.string()));
  }
  std::sort(files.begin(), files.end(), [](const auto& a, const auto& b) { return a > b; });
  for (const auto& [step, file] : files) {
    try {
      r.checkpoint = read_checkpoint(file);
      r.file = file;
      return r;
    } catch (const Error& e) {
      r.skipped.push_back(fmt::format("{}: {}", file.string(), e.what()));
    }
  }
  std::string why = files.empty() && r.skipped.empty() ? "none was written" : "every file is damaged";
  for (const auto& s : r.skipped) why += "\n  " + s;
  throw IoError(fmt::format("'{}' has no checkpoint to resume from ({})", run_dir.string(), why));
}

}  // namespace capsflow::io
