#include "capsflow/sim/membrane_output.hpp"

#include <fmt/format.h>

#include "capsflow/subdivision/surface_geometry.hpp"

namespace capsflow::sim {

MembraneOutput::MembraneOutput(const std::filesystem::path& run_dir, const std::vector<Capsule>& capsules, long keep_up_to_step)
    : series_(run_dir, keep_up_to_step) {
  for (const auto& c : capsules)
    topology_.push_back(std::make_unique<mesh::Topology>(c.mesh.faces, static_cast<int>(c.mesh.vertices.size())));
}

void MembraneOutput::write(long step, double t, const std::vector<Capsule>& capsules) {
  std::vector<io::SurfaceSnapshot> snaps;
  for (std::size_t c = 0; c < capsules.size(); ++c) {
    const Capsule& cap = capsules[c];
    io::SurfaceSnapshot s;
    s.name = fmt::format("capsule_{}", c);
    s.points = cap.x;
    s.triangles = cap.mesh.faces;
    const auto curv = subdivision::vertex_curvatures(*topology_[c], cap.mesh.faces, cap.x, cap.stencils->mode());
    std::vector<double> H(curv.kappa_m.size()), force_magnitude(cap.F.size());
    for (std::size_t i = 0; i < H.size(); ++i) H[i] = -curv.kappa_m[i];
    for (std::size_t i = 0; i < cap.F.size(); ++i) force_magnitude[i] = norm(cap.F[i]);
    s.vertex_scalars = {{"mean_curvature", std::move(H)}, {"gaussian_curvature", curv.gaussian},
                        {"force_magnitude", std::move(force_magnitude)}};
    s.vertex_vectors = {{"force", cap.F}};
    snaps.push_back(std::move(s));
  }
  series_.write(step, t, snaps);
}

}  // namespace capsflow::sim
