#pragma once
// Checkpoint files: the complete state of a run as named arrays of doubles,
// with the step, the time and the configuration fingerprint, in
// RUN/checkpoint/step_NNNNNNNNN.h5. Each file is written under a temporary
// name and renamed, carries a checksum (64-bit FNV-1a over every array's
// bytes, in order), is read back and its checksum compared before it counts
// (a failed write is a WriteError and the older files stay), and only then
// are all but the newest `keep` files deleted. Reading takes the file with
// the newest step stored inside whose checksum matches, skipping (and
// reporting) damaged ones; a checkpoint of another configuration is refused.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace capsflow::io {

struct Checkpoint {
  std::string fingerprint;  // of the configuration the run was started with
  long step = 0;
  double t = 0;
  std::vector<std::pair<std::string, std::vector<double>>> arrays;

  const std::vector<double>& array(const std::string& name) const;  // IoError if missing
};

std::uint64_t checkpoint_checksum(const Checkpoint& c);

// Writes RUN/checkpoint/step_<step>.h5 and deletes all but the newest `keep`.
std::filesystem::path write_checkpoint(const std::filesystem::path& run_dir, const Checkpoint& c, int keep = 2);

// One checkpoint file, its checksum verified; IoError if it does not read or is damaged.
Checkpoint read_checkpoint(const std::filesystem::path& file);

struct CheckpointRead {
  Checkpoint checkpoint;
  std::filesystem::path file;
  std::vector<std::string> skipped;  // damaged files passed over, with the reason
};
// The newest intact checkpoint of RUN; IoError if there is none.
CheckpointRead read_latest_checkpoint(const std::filesystem::path& run_dir);

}  // namespace capsflow::io
