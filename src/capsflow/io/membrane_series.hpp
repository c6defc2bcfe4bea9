#pragma once
// Membrane output that ParaView opens: one HDF5 file per output step
// (RUN/capsules/step_NNNNNN.h5, a group per capsule with its points,
// triangles and per-vertex fields) and RUN/capsules.xdmf, a temporal
// collection of all steps rewritten atomically after each one, so it always
// describes complete files only.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "capsflow/core/vec3.hpp"

namespace capsflow::io {

struct SurfaceSnapshot {
  std::string name;                            // HDF5 group, e.g. "capsule_0"
  std::vector<Vec3> points;                    // [a]
  std::vector<std::array<int, 3>> triangles;   // counter-clockwise from outside
  std::vector<std::pair<std::string, std::vector<double>>> vertex_scalars;  // one value per point
  std::vector<std::pair<std::string, std::vector<Vec3>>> vertex_vectors;    // one vector per point
  std::vector<std::pair<std::string, std::vector<double>>> element_scalars; // one value per triangle
};

class MembraneSeries {
 public:
  // With `keep_up_to_step` >= 0 (a resumed run), the steps of an existing
  // capsules.xdmf up to that step are kept and new ones appended after them.
  explicit MembraneSeries(std::filesystem::path run_dir, long keep_up_to_step = -1);
  // Writes capsules/step_<step>.h5 and rewrites capsules.xdmf.
  void write(long step, double t, const std::vector<SurfaceSnapshot>& capsules);
  const std::filesystem::path& xdmf_path() const { return xdmf_; }

 private:
  struct Entry {
    long step;
    double t;
    std::string file;  // relative to the run directory
    struct Capsule {
      std::string name;
      std::size_t points, triangles;
      std::vector<std::string> scalars, vectors, element_scalars;
    };
    std::vector<Capsule> capsules;
  };
  std::string xdmf() const;

  std::filesystem::path dir_, xdmf_;
  std::string kept_;  // XDMF step grids carried over from before a resume
  std::vector<Entry> entries_;
};

}  // namespace capsflow::io
