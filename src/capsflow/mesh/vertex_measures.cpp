#include "capsflow/mesh/vertex_measures.hpp"

#include <algorithm>

namespace capsflow::mesh {

void vertex_normals(std::span<const Face> faces, std::span<const Vec3> x, std::vector<Vec3>& normals) {
  normals.resize(x.size());
  std::fill(normals.begin(), normals.end(), Vec3{0, 0, 0});
  for (const Face& f : faces) {
    const Vec3 n = cross(x[f[1]] - x[f[0]], x[f[2]] - x[f[0]]);  // twice the face area along its normal
    for (int v : f) normals[v] += n;
  }
  for (Vec3& n : normals) {
    const double l = norm(n);
    if (l > 0) n = n / l;
  }
}

void vertex_areas(std::span<const Face> faces, std::span<const Vec3> x, std::vector<double>& area) {
  area.assign(x.size(), 0.0);
  for (const Face& f : faces) {
    const double third = norm(cross(x[f[1]] - x[f[0]], x[f[2]] - x[f[0]])) / 6.0;
    for (int v : f) area[v] += third;
  }
}

}  // namespace capsflow::mesh
