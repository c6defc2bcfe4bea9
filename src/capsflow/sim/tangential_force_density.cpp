#include "capsflow/sim/tangential_force_density.hpp"

#include <algorithm>
#include <array>

#include "capsflow/sim/capsule_loop.hpp"

namespace capsflow::sim {

void TangentialForceDensity::compute(const ib::MarkerTransfer& transfer, const std::vector<std::vector<Vec3>>& normals,
                                     const std::vector<const std::vector<Vec3>*>& forces,
                                     const std::vector<std::vector<Vec3>*>& out) {
  const std::size_t n = forces.size();
  if (tangential_.size() != n) {
    tangential_.resize(n);
    sets_.resize(n);
  }
  for (std::size_t c = 0; c < n; ++c) {
    tangential_[c].resize(forces[c]->size());
    sets_[c] = &tangential_[c];
  }
  for_each_capsule(static_cast<int>(n), [&](int c) {
    const auto& F = *forces[c];
    const auto& nc = normals[c];
    for (std::size_t i = 0; i < F.size(); ++i) tangential_[c][i] = F[i] - dot(F[i], nc[i]) * nc[i];
  });
  for (auto* a : {&field_.x, &field_.y, &field_.z}) std::fill(a->begin(), a->end(), 0.0);
  const std::array<double*, 3> fields{field_.x.data(), field_.y.data() + grid_.plane(), field_.z.data()};
  transfer.spread(sets_, fields);  // y: skip the bottom wall level, as the step's spread does
  transfer.interpolate({fields[0], fields[1], fields[2]}, out);
}

}  // namespace capsflow::sim
