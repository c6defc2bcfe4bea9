#pragma once
// Every file capsflow writes goes through check_write: a write that did not
// reach the file (disk full, `ulimit -f`, quota, I/O error) is a WriteError
// naming the file, never a silently short file logged as written.
//
// Test hook: CAPSFLOW_FAIL_WRITE=NAME:N[:silent] makes the N-th checked write
// of a file whose path contains NAME fail as if the disk were full; with
// `silent` the write is reported as done but a quarter of the file is zeroed
// (the hole a lost pwrite leaves), so that only reading the data back (the
// checksum of a checkpoint) can notice. Nothing else reads the variable.
#include <filesystem>
#include <string>

namespace capsflow::io {

// Throws WriteError(file, why) unless `ok`. A write the hook fails loudly
// throws too; one it fails silently cuts `on_disk` (the file that holds the
// data, under its temporary name; default `file`) and returns.
void check_write(const std::filesystem::path& file, bool ok, const std::string& why = "the write failed (disk full?)",
                 const std::filesystem::path& on_disk = {});

// Forces `file` to the disk (fsync) before an older copy is deleted; WriteError if that fails.
void sync_file(const std::filesystem::path& file);

}  // namespace capsflow::io
