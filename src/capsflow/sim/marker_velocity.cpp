#include "capsflow/sim/marker_velocity.hpp"

#include <array>

#include "capsflow/fluid/operators.hpp"
#include "capsflow/ib/velocity_correction.hpp"
#include "capsflow/sim/capsule_loop.hpp"

namespace capsflow::sim {

using config::VelocityCorrectionChoice;

void TangentialForces::project(const std::vector<const std::vector<Vec3>*>& forces,
                               const std::vector<std::vector<Vec3>>& normals) {
  const std::size_t n = forces.size();
  tangential.resize(n);
  g.resize(n);
  tangential_sets.resize(n);
  g_sets.resize(n);
  for (std::size_t c = 0; c < n; ++c) {
    tangential[c].resize(forces[c]->size());
    g[c].resize(forces[c]->size());
    tangential_sets[c] = &tangential[c];
    g_sets[c] = &g[c];
  }
  for_each_capsule(static_cast<int>(n), [&](int c) {
    const auto& F = *forces[c];
    const auto& nc = normals[c];
    for (std::size_t i = 0; i < F.size(); ++i) tangential[c][i] = F[i] - dot(F[i], nc[i]) * nc[i];
  });
}

MarkerVelocity::MarkerVelocity(const fluid::Grid& grid, ib::Kernel kernel, VelocityCorrectionChoice choice)
    : grid_(grid), spec_(ib::kernel_spec(kernel)), choice_(choice) {
  if (choice_ != VelocityCorrectionChoice::none) sharpened_ = fluid::StaggeredVector(grid_);
  if (needs_normals()) tangential_field_ = fluid::StaggeredVector(grid_);
}

void MarkerVelocity::spread_tangential(const ib::MarkerTransfer& transfer, const std::vector<std::vector<Vec3>>& normals,
                                       const std::vector<const std::vector<Vec3>*>& forces) {
  if (!needs_normals()) return;
  t_.project(forces, normals);
  // S (P_t F) from zero, each thread zeroing its own levels; y: past the bottom wall level (the wall
  // levels stay 0 from the construction).
  auto& t = tangential_field_;
  const std::array<double*, 3> fields{t.x.data(), t.y.data() + grid_.plane(), t.z.data()};
  const std::array<double, 3> zero{0.0, 0.0, 0.0};
  transfer.spread(t_.tangential_sets, fields, &zero);
  transfer.interpolate({fields[0], fields[1], fields[2]}, t_.g_sets);
}

void MarkerVelocity::interpolate(const ib::MarkerTransfer& transfer, const fluid::StaggeredVector& u, double u_bottom,
                                 double u_top, const std::vector<std::vector<Vec3>>& normals,
                                 const std::vector<double>& kink_viscosity, const std::vector<std::vector<Vec3>*>& out) {
  const fluid::StaggeredVector* v = &u;
  if (choice_ != VelocityCorrectionChoice::none) {
    fluid::sharpen(grid_, u, u_bottom, u_top, spec_.second_moment, sharpened_);
    v = &sharpened_;
  }
  transfer.interpolate({v->x.data(), v->y.data() + grid_.plane(), v->z.data()}, out);
  if (!needs_normals()) return;
  const std::array<double, 3> spacing{grid_.hx, grid_.hy, grid_.hz};
  for_each_capsule(static_cast<int>(out.size()), [&](int c) {
    ib::add_kink_term(spec_.kink_coefficient, spacing, kink_viscosity[c], normals[c], t_.g[c], *out[c]);
  });
}

}  // namespace capsflow::sim
