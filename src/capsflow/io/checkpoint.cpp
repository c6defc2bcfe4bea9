#include "capsflow/io/checkpoint.hpp"

#include <fmt/format.h>
#include <hdf5.h>

#include <algorithm>
#include <cstring>

#include "capsflow/core/error.hpp"
#include "capsflow/io/hdf5_file.hpp"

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
  std::sort(files.begin(), files.end());  // zero-padded step numbers sort in time order
  return files;
}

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

std::vector<double> code_points(const std::string& s) { return {s.begin(), s.end()}; }

}  // namespace

fs::path write_checkpoint(const fs::path& run_dir, const Checkpoint& c, int keep) {
  const fs::path dir = run_dir / "checkpoint";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw IoError(fmt::format("cannot create '{}': {}", dir.string(), ec.message()));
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
  auto files = checkpoint_files(dir);
  while (static_cast<int>(files.size()) > keep) {
    fs::remove(files.front(), ec);
    files.erase(files.begin());
  }
  return file;
}

CheckpointRead read_latest_checkpoint(const fs::path& run_dir) {
  const auto files = checkpoint_files(run_dir / "checkpoint");
  CheckpointRead r;
  for (auto it = files.rbegin(); it != files.rend(); ++it) {
    try {
      r.checkpoint = read_checkpoint(*it);
      r.file = *it;
      return r;
    } catch (const Error& e) {
      r.skipped.push_back(fmt::format("{}: {}", it->string(), e.what()));
    }
  }
  std::string why = files.empty() ? "none was written" : "every file is damaged";
  for (const auto& s : r.skipped) why += "\n  " + s;
  throw IoError(fmt::format("'{}' has no checkpoint to resume from ({})", run_dir.string(), why));
}

}  // namespace capsflow::io
