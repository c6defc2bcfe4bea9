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
  std::size_t samples() const;
};

class FieldSeries {
 public:
  // With `keep_up_to_step` >= 0 (a resumed run), the steps of an existing
  // fields.xdmf up to that step are kept and new ones appended after them;
  // the files of later steps (written after the checkpoint) are removed.
  explicit FieldSeries(std::filesystem::path run_dir, long keep_up_to_step = -1);
  // Writes fields/step_<step>.h5 (datasets named as the fields, plus the
  // sample coordinates /x, /y and, for a volume, /z) and rewrites fields.xdmf.
  void write(long step, double t, const FieldSnapshot& snapshot);
  const std::filesystem::path& xdmf_path() const { return xdmf_; }

 private:
  std::filesystem::path dir_, xdmf_;
  std::string kept_, written_;  // XDMF step grids from before a resume; and of this run
};

}  // namespace capsflow::io
