#include "capsflow/ib/velocity_correction.hpp"

#include <cstddef>

namespace capsflow::ib {

void add_kink_term(double gamma, const std::array<double, 3>& spacing, double viscosity, std::span<const Vec3> normals,
                   std::span<const Vec3> force_density, std::span<Vec3> velocity) {
  const double hx2 = spacing[0] * spacing[0], hy2 = spacing[1] * spacing[1], hz2 = spacing[2] * spacing[2];
  const double scale = gamma / viscosity;
  for (std::size_t i = 0; i < velocity.size(); ++i) {
    const Vec3& n = normals[i];
    const Vec3& g = force_density[i];
    const double hn2 = n.x * n.x * hx2 + n.y * n.y * hy2 + n.z * n.z * hz2;  // h_n^2 of (V1)
    velocity[i] += (scale * hn2) * (g - dot(g, n) * n);                        // the tangential part only
  }
}

}  // namespace capsflow::ib
