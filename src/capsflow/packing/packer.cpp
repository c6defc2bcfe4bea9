#include "capsflow/packing/packer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "capsflow/core/error.hpp"
#include "capsflow/packing/contact.hpp"
#include "capsflow/packing/random.hpp"

namespace capsflow::packing {

AxisAngle orientation_of(const Placement& p) { return axis_angle(p.rotation); }
Mat3 rotation_matrix(const AxisAngle& o) { return rotation_from_axis_angle(o.axis, o.angle); }

double volume_fraction(const PackingRequest& r) {
  return r.count * r.shape.volume / (r.box.x * r.box.y * r.box.z);
}

namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;

double wrap(double x, double L) { return x - L * std::floor(x / L + 0.5); }  // into [-L/2, L/2)

// A body with what the tests need, all at scale 1: the shape matrix of its
// bounding ellipsoid and its exact half-extent along y.
struct Body {
  Placement p;
  Mat3 M;
  double half_height = 0;
};

// The geometry of one request, shared by the packer and the checker.
class Geometry {
 public:
  explicit Geometry(const PackingRequest& r)
      : req_(r), axes_(r.shape.bounding_ellipsoid(0.5 * r.min_gap)),
        reach_(2.0 * std::max({axes_.x, axes_.y, axes_.z})), inner_reach_(2.0 * std::min({axes_.x, axes_.y, axes_.z})) {}

  Body body(const Placement& p) const {
    // The matrix the capsule set-up will build from the written axis-angle.
    const Mat3 R = rotation_matrix(orientation_of(p));
    const Vec3 y_in_body{R.m[1][0], R.m[1][1], R.m[1][2]};  // R^T e_y
    return {p, shape_matrix(R, axes_), req_.shape.support(y_in_body)};
  }
  double wall_room() const { return 0.5 * req_.box.y - req_.wall_gap; }  // |y| + extent must stay below
  bool wall_ok(const Body& b, double s) const { return std::abs(b.p.center.y) + s * b.half_height <= wall_room(); }

  // Centre offsets b - a over the periodic images that can be in reach at scale s.
  template <class F>
  void for_images(const Body& a, const Body& b, double s, F&& f) const {
    Vec3 d = b.p.center - a.p.center;
    d.x = wrap(d.x, req_.box.x);  // the nearest image; others only in a short box
    d.z = wrap(d.z, req_.box.z);
    const int images = req_.box.x < 2 * reach_ || req_.box.z < 2 * reach_ ? 1 : 0;
    for (int ix = -images; ix <= images; ++ix)
      for (int iz = -images; iz <= images; ++iz) {
        const Vec3 r{d.x + ix * req_.box.x, d.y, d.z + iz * req_.box.z};
        if (norm(r) < s * reach_ && !f(r)) return;
      }
  }
  bool pair_ok(const Body& a, const Body& b, double s) const {
    bool ok = true;
    for_images(a, b, s, [&](const Vec3& r) {
      // Inscribed spheres overlapping: the ellipsoids overlap (no search needed).
      return ok = norm(r) >= s * inner_reach_ && separated(r / s, a.M, b.M);
    });
    return ok;
  }
  // The scale at which the pair would touch, or `cap` if that is larger.
  double pair_scale(const Body& a, const Body& b, double cap) const {
    double s = cap;
    for_images(a, b, cap, [&](const Vec3& r) {
      s = std::min(s, std::sqrt(contact_function(r, a.M, b.M)));
      return true;
    });
    return s;
  }
  const Vec3& bounding_axes() const { return axes_; }

 private:
  const PackingRequest& req_;
  Vec3 axes_;     // bounding ellipsoid of the shape grown by min_gap / 2
  double reach_;        // two of its largest semi-axes: no contact beyond
  double inner_reach_;  // two of its smallest: overlap within
};

Quaternion random_rotation(Random& rng) {
  // Shoemake (1992): uniform on the unit quaternions, hence on SO(3).
  const double u1 = rng.uniform(), u2 = rng.uniform(), u3 = rng.uniform();
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  return {b * std::cos(two_pi * u3), a * std::sin(two_pi * u2), a * std::cos(two_pi * u2), b * std::sin(two_pi * u3)};
}

Vec3 random_direction(Random& rng) {
  const double z = rng.uniform(-1, 1), phi = rng.uniform(0, two_pi), r = std::sqrt(1 - z * z);
  return {r * std::cos(phi), r * std::sin(phi), z};
}


class Packer {
 public:
  Packer(const PackingRequest& r) : req_(r), geo_(r), rng_(r.seed) {}

  PackingResult run() {
    check_possible();
    place_initial();
    PackingResult out;
    std::vector<double> history;  // scale after each sweep, for the stall test
    long sweep = 0;
    while (s_ < 1.0) {
      if (sweep >= req_.max_sweeps) fail(fmt::format("not reached within suspension.max_sweeps = {} sweeps", req_.max_sweeps));
      sweep_once();
      grow();
      history.push_back(s_);
      ++sweep;
      if (req_.progress && sweep % 100 == 0) req_.progress(sweep, s_);
      // Jammed: the last 500 sweeps grew the scale by less than 1/1000 of what is missing.
      constexpr long window = 500;
      if (s_ < 1.0 && sweep > window && s_ - history[static_cast<std::size_t>(sweep - 1 - window)] < 1e-3 * (1.0 - s_))
        fail(fmt::format("growth stalled (jammed) after {} sweeps", sweep));
    }
    for (const auto& b : bodies_) out.placements.push_back(b.p);
    out.volume_fraction = volume_fraction(req_);
    out.sweeps = sweep;
    if (auto why = check_packing(req_, out.placements); !why.empty())
      throw NumericalError("internal: the packing fails its own check: " + why);
    return out;
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    const double reached = volume_fraction(req_) * s_ * s_ * s_;
    throw ConfigError(fmt::format(
        "[suspension]: cannot pack {} capsules (volume fraction {:.4f}) in the box {} x {} x {} with min_gap = {} and "
        "wall_gap = {}: {}; reached scale {:.4f} of the full size, i.e. volume fraction {:.4f}. Use fewer capsules, a "
        "larger box, smaller gaps, or more sweeps",
        req_.count, volume_fraction(req_), req_.box.x, req_.box.y, req_.box.z, req_.min_gap, req_.wall_gap, why, s_,
        reached));
  }

  void check_possible() const {
    const Vec3& e = geo_.bounding_axes();
    const double diameter = 2 * std::max({e.x, e.y, e.z});
    if (req_.count < 1) throw ConfigError("[suspension]: count must be at least 1");
    if (req_.box.x <= diameter || req_.box.z <= diameter)
      throw ConfigError(fmt::format(
          "[suspension]: the box ({} x {} x {}) must be longer in x and z than a capsule with its gap ({:.4g} a), "
          "or a capsule would touch its own periodic image",
          req_.box.x, req_.box.y, req_.box.z, diameter));
    double thinnest = 1e300;  // least half-width of the shape over directions
    for (int k = 0; k <= 90; ++k) {
      const double t = 0.5 * std::numbers::pi * k / 90;
      for (const Vec3& n : {Vec3{std::sin(t), 0, std::cos(t)}, Vec3{0, std::sin(t), std::cos(t)}, Vec3{std::sin(t), std::cos(t), 0}})
        thinnest = std::min(thinnest, req_.shape.support(n));
    }
    if (geo_.wall_room() <= thinnest)
      throw ConfigError(fmt::format(
          "[suspension]: no capsule fits between the walls: Ly / 2 - wall_gap = {:.4g} a, and the capsule is {:.4g} a "
          "thick at its thinnest (half-width)",
          geo_.wall_room(), thinnest));
    check_reachable();
  }

  // Refused at once rather than after minutes of sweeps: the bounding bodies
  // of a random packing jam near 60 % of the box, which for red cells with
  // min_gap = 0.1 is 35 % of cell volume (measured: 60 % asked in 16 x 4 x 16
  // jammed at 35 %; 30 % takes 2600 sweeps).
  void check_reachable() const {
    constexpr double reachable = 0.58;  // bounding-body fraction of the box
    const Vec3& e = geo_.bounding_axes();
    const double body = 4.0 / 3.0 * std::numbers::pi * e.x * e.y * e.z, box = req_.box.x * req_.box.y * req_.box.z;
    const double fraction = req_.count * body / box;
    if (fraction <= reachable) return;
    const int most = static_cast<int>(reachable * box / body);
    throw ConfigError(fmt::format(
        "[suspension]: {} capsules cannot be packed: with min_gap = {} each needs a bounding body of {:.3g} a^3, and {} "
        "of them would fill {:.0f} % of the box, more than the {:.0f} % a random packing reaches (volume fraction {:.4f} "
        "asked, about {:.4f} reachable, at most {} capsules); lower suspension.count or suspension.volume_fraction, "
        "enlarge domain.size, or lower suspension.min_gap",
        req_.count, req_.min_gap, body, req_.count, 100 * fraction, 100 * reachable, volume_fraction(req_),
        volume_fraction(req_) * most / req_.count, most));
  }

  Placement random_placement(double s) {
    for (;;) {
      Placement p;
      p.rotation = random_rotation(rng_);
      const double x = rng_.uniform(-0.5, 0.5) * req_.box.x, z = rng_.uniform(-0.5, 0.5) * req_.box.z;
      const double u = rng_.uniform(-1, 1);
      const Body b = geo_.body(p);
      const double room = geo_.wall_room() - s * b.half_height;
      if (room <= 0) continue;  // this orientation does not fit at this scale; draw another
      p.center = {x, u * room, z};
      return p;
    }
  }

  // Random sequential addition at a small scale; halves the scale until all fit.
  void place_initial() {
    for (s_ = 0.5; s_ > 1e-3; s_ *= 0.5) {
      bodies_.clear();
      bool all = true;
      for (int i = 0; i < req_.count && all; ++i) {
        all = false;
        for (int attempt = 0; attempt < 1000 && !all; ++attempt) {
          const Body b = geo_.body(random_placement(s_));
          all = fits(b, -1, s_);
          if (all) bodies_.push_back(b);
        }
      }
      if (all) return;
    }
    fail("even at 1/1000 of their size the capsules do not fit by random addition");
  }

  bool fits(const Body& b, int skip, double s) const {
    if (!geo_.wall_ok(b, s)) return false;
    for (std::size_t j = 0; j < bodies_.size(); ++j)
      if (static_cast<int>(j) != skip && !geo_.pair_ok(b, bodies_[j], s)) return false;
    return true;
  }

  bool try_move(int i, const Body& b) {
    if (!fits(b, i, s_)) return false;
    bodies_[static_cast<std::size_t>(i)] = b;
    return true;
  }

  void sweep_once() {
    int moved = 0, turned = 0;
    const int n = static_cast<int>(bodies_.size());
    for (int i = 0; i < n; ++i) {
      Body b = bodies_[static_cast<std::size_t>(i)];  // a translation keeps M and the extent
      b.p.center.x = wrap(b.p.center.x + rng_.uniform(-step_, step_), req_.box.x);
      b.p.center.y += rng_.uniform(-step_, step_);
      b.p.center.z = wrap(b.p.center.z + rng_.uniform(-step_, step_), req_.box.z);
      moved += try_move(i, b);
      Placement p = bodies_[static_cast<std::size_t>(i)].p;
      const Vec3 axis = random_direction(rng_);
      p.rotation = normalized(quaternion_from_axis_angle(axis, rng_.uniform(-turn_, turn_)) * p.rotation);
      turned += try_move(i, geo_.body(p));
    }
    // Aim at 40 % acceptance (a common choice for hard-body Monte Carlo).
    const double max_step = 0.5 * std::min(req_.box.x, req_.box.z);
    step_ = std::clamp(step_ * (moved > 0.4 * n ? 1.05 : 0.95), 1e-7, max_step);
    turn_ = std::clamp(turn_ * (turned > 0.4 * n ? 1.05 : 0.95), 1e-7, std::numbers::pi);
  }

  void grow() {
    double s_max = 1.0;
    for (std::size_t i = 0; i < bodies_.size(); ++i) {
      const Body& b = bodies_[i];
      s_max = std::min(s_max, (geo_.wall_room() - std::abs(b.p.center.y)) / b.half_height);
      for (std::size_t j = i + 1; j < bodies_.size(); ++j) s_max = geo_.pair_scale(b, bodies_[j], s_max);
    }
    // contact_function is a lower bound, so s_max never reaches an overlap.
    s_ = s_max >= 1.0 ? 1.0 : std::max(s_, s_ + 0.5 * (s_max - s_));
  }

  const PackingRequest& req_;
  Geometry geo_;
  Random rng_;
  std::vector<Body> bodies_;
  double s_ = 0.5;
  double step_ = 0.5, turn_ = 0.5;  // trial translation [a] and rotation [rad] ranges
};

}  // namespace

PackingResult pack(const PackingRequest& request) { return Packer(request).run(); }

std::string check_packing(const PackingRequest& request, const std::vector<Placement>& placements) {
  const Geometry geo(request);
  std::vector<Body> bodies;
  for (const auto& p : placements) bodies.push_back(geo.body(p));
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    if (!geo.wall_ok(bodies[i], 1.0))
      return fmt::format("capsule {} at y = {} reaches within wall_gap of a wall", i, bodies[i].p.center.y);
    for (std::size_t j = i + 1; j < bodies.size(); ++j)
      if (!geo.pair_ok(bodies[i], bodies[j], 1.0)) return fmt::format("capsules {} and {} are closer than min_gap", i, j);
  }
  return "";
}

}  // namespace capsflow::packing
