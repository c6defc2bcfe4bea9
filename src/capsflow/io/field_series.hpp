#pragma once
// Fluid output that ParaView opens: one HDF5 file per output step
// (RUN/fields/step_NNNNNN.h5) with fields sampled at the cell centres of a
// uniform grid (the whole volume or one plane), and RUN/fields.xdmf, a
// temporal collection of all steps, rewritten atomically after each one so
// that it always describes complete files only (as io::MembraneSeries).
//
// Layout (x fastest, as XDMF's CoRectMesh wants): a volume has shape
// (Nz, Ny, Nx); a snapshot of a plane, given as (Ny, Nx), is written as a
// volume one node thick, (1, Ny, Nx); a vector field has a trailing dimension
// 3 (components x, y, z). The geometry is a 3DCoRectMesh (ORIGIN_DXDYDZ)
// whose nodes are the cell centres, so the attributes are node-centred on it.
#include <mpi.h>

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace capsflow::io {

struct FieldSnapshot {
  std::vector<std::size_t> shape;   // {Nz, Ny, Nx} or {Ny, Nx}
  std::array<double, 3> origin{};   // first sample (x, y, z) [a]; a plane's z is its position
  std::array<double, 3> spacing{};  // (hx, hy, hz) [a]
  std::vector<std::pair<std::string, std::vector<double>>> scalars;  // one value per sample
  std::vector<std::pair<std::string, std::vector<double>>> vectors;  // three per sample, components fastest
  // The samples' rows y_first .. y_first + y_count - 1 (all of them by default): on MPI slabs a
  // rank's part of the snapshot, its own y-levels, with `shape` still the whole snapshot's.
  bool part = false;
  std::size_t y_first = 0, y_count = 0;  // the rows of a part (which may hold none)
  std::size_t samples() const;  // of the whole snapshot
  std::size_t rows() const;     // held here: y_count of a part, else the whole Ny
};

// fields/step_<step>.h5 of a run directory.
std::filesystem::path field_file(long step);

// Writes RUN/fields/step_<step>.h5. On a communicator: collective, each rank writing its rows of
// the snapshot (every rank passing the same shape, names and coordinates), one shared file.
void write_field_file(const std::filesystem::path& run_dir, long step, double t, const FieldSnapshot& snapshot,
                      MPI_Comm comm = MPI_COMM_NULL);

class FieldSeries {
 public:
  // With `keep_up_to_step` >= 0 (a resumed run), the steps of an existing
  // fields.xdmf up to that step are kept and new ones appended after them;
  // the files of later steps (written after the checkpoint) are removed.
  explicit FieldSeries(std::filesystem::path run_dir, long keep_up_to_step = -1);
  // Writes fields/step_<step>.h5 (datasets named as the fields, plus the
  // sample coordinates /x, /y and, for a volume, /z) and rewrites fields.xdmf.
  void write(long step, double t, const FieldSnapshot& snapshot);
  // Rewrites fields.xdmf with the step whose file the ranks wrote together (write_field_file):
  // `snapshot` gives the shape and names (its values are not read).
  void record(long step, double t, const FieldSnapshot& snapshot);
  const std::filesystem::path& xdmf_path() const { return xdmf_; }

 private:
  std::filesystem::path dir_, xdmf_;
  std::string kept_, written_;  // XDMF step grids from before a resume; and of this run
};

}  // namespace capsflow::io
