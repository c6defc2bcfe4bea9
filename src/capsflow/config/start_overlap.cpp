#include "capsflow/config/start_overlap.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "capsflow/core/rotation.hpp"
#include "capsflow/mesh/shapes.hpp"
#include "capsflow/packing/contact.hpp"

namespace capsflow::config {

namespace {

// A body inside the capsule: its semi-axes and shape matrix.
struct Inner {
  Vec3 centre;
  Mat3 M;
  double radius;  // of a ball containing the body, for a quick test
};

Inner inner_body(const CapsuleConfig& c) {
  Vec3 axes{1, 1, 1};
  if (c.shape == Shape::ellipsoid && c.axes) axes = {(*c.axes)[0], (*c.axes)[1], (*c.axes)[2]};
  if (c.shape == Shape::biconcave) {
    // The thinnest centre of all length scales (rim radius 1): the ball there is inside every cell.
    const double r = mesh::EvansFung::half_thickness(0.0, 1.0);
    axes = {r, r, r};
  }
  const auto R = c.rotation();
  Mat3 Q;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) Q.m[i][j] = R[i][j];
  return {{c.center[0], c.center[1], c.center[2]}, packing::shape_matrix(Q, axes), std::max({axes.x, axes.y, axes.z})};
}

// The image of b's centre nearest a's (x and z periodic) and whether it is an image.
std::pair<Vec3, bool> nearest_offset(const Vec3& a, const Vec3& b, const Real3& L) {
  Vec3 r = b - a;
  const Vec3 direct = r;
  r.x -= L[0] * std::round(r.x / L[0]);
  r.z -= L[2] * std::round(r.z / L[2]);
  return {r, r.x != direct.x || r.z != direct.z};
}

}  // namespace

std::vector<StartOverlap> start_overlaps(const Config& cfg) {
  std::vector<Inner> bodies;
  for (const auto& c : cfg.capsules) bodies.push_back(inner_body(c));
  std::vector<StartOverlap> out;
  for (std::size_t i = 0; i < bodies.size(); ++i)
    for (std::size_t j = i + 1; j < bodies.size(); ++j) {
      const auto [r, image] = nearest_offset(bodies[i].centre, bodies[j].centre, cfg.domain.size);
      const double d = norm(r);
      if (d >= bodies[i].radius + bodies[j].radius) continue;
      const double F = packing::contact_function(r, bodies[i].M, bodies[j].M);
      if (F >= 1.0) continue;
      // sqrt(F) is the factor by which both could grow before touching: along the line of the
      // centres the surfaces overlap by about d (1/sqrt(F) - 1) (exact for spheres).
      const std::string gap = d == 0 ? std::string("they have the same centre")
                                     : fmt::format("their centres are {:.4g} a apart{} and their surfaces overlap by "
                                                   "about {:.3g} a",
                                                   d, image ? " through the periodic boundary" : "", d * (1.0 / std::sqrt(F) - 1.0));
      out.push_back({i, j,
                     fmt::format("capsule[{0}] and capsule[{1}] overlap at the start: {2}; move capsule[{1}].center so "
                                 "that their surfaces are apart",
                                 i, j, gap)});
    }
  return out;
}

}  // namespace capsflow::config
