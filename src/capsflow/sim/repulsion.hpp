#pragma once
// Short-range repulsion between membranes and from the walls: the contact
// force of a dense suspension (docs/suspension.md, "Contact forces").
//
// Why: the immersed boundary smooths the velocity over 4 h, so the flow in a
// gap narrower than about h between two membranes (the lubrication film that
// keeps real cells apart) is not resolved, and nothing stops two cells that
// are pressed together from interpenetrating (the 74-cell runs went unstable
// at shear-rate time 7-8 without it). Near a wall, the kernel may not reach
// through it (ib/transfer.cpp): a control point closer than 2 h_y stops the run.
// Both are handled like this in most immersed-boundary codes for blood, with a
// short-range force standing in for the unresolved film.
//
// The law: a traction (force per membrane area) along the other surface's
// normal, acting on the control points of a capsule,
//     P(d) = strength (1 - d/range)^2   for 0 <= d < range,
//     P(d) = strength                   for d < 0 (overlap),
//     P(d) = 0                          for d >= range,
// C1 at d = range, so that it switches on smoothly. The gap d of control
// point p of capsule A to capsule B is the signed distance of p to the tangent
// plane of the nearest limit-surface sample q of B (sim/contact.hpp),
// d = (p - q) . n_q; the force on the fluid at p is
//     F_p += A_p P(d) n_q,
// A_p the control point's area (a third of its control triangles). Summed over
// the pair it is zero to the extent that the facing patches have equal areas
// and opposite normals: exact momentum balance is not imposed (the walls take
// any excess). For the walls, d is the distance from p to the edge of the
// layer 2 h_y thick the kernel cannot enter, and the push is along -y at the
// upper wall, +y at the lower, with range wall_range.
//
// Time step: the stiffness per area is k = 2 strength / range at contact; a
// patch of size L relaxes at the rate k L / (4 pi mu) in Stokes flow (a
// Fourier mode of wavelength L on a sheet), so for patches up to a cell size
// (L ~ 4 a) the explicit step needs dt < 2 range / strength
// (stable_time_step in sim/simulation.hpp).
//
// Cost: linear in the number of capsules for a bounded number of neighbours.
// Pairs are pruned by bounding boxes (N^2 tests, a few thousand for 74 cells),
// then only control points inside the other capsule's box grown by the range
// query its binned samples. All buffers are kept between steps.
// Determinism: each capsule's forces are summed by one thread in a fixed
// order (neighbours by index and image, points by index).
#include <vector>

#include "capsflow/config/config.hpp"
#include "capsflow/sim/capsule.hpp"
#include "capsflow/sim/capsule_owners.hpp"
#include "capsflow/sim/contact.hpp"

namespace capsflow::sim {

// The traction of the law above [mu shear rate a] at gap d [a].
double repulsion_traction(double strength, double range, double d);

// The ranges [a] the configuration gives at smallest grid spacing h: range "auto" = 2 h
// (the gap the immersed boundary still resolves), wall_range "auto" = range.
struct RepulsionRanges {
  double range, wall_range;
};
RepulsionRanges repulsion_ranges(const config::RepulsionConfig& cfg, double h);

class Repulsion {
 public:
  // `h`: the smallest grid spacing (range "auto" = 2 h); `Lx`, `Ly`, `Lz`: the box [a]; `wall_layer`: the thickness of the layer at
  // each wall the kernel may not enter (2 h_y) [a].
  Repulsion(const config::RepulsionConfig& cfg, double h, double Lx, double Ly, double Lz, double wall_layer);

  bool active() const { return strength_ > 0; }
  double range() const { return range_; }
  double wall_range() const { return wall_range_; }

  // Adds the repulsive forces to every capsule's F. Call after the membrane
  // forces of this step (it uses each capsule's limit-surface jets from them).
  // On MPI slabs (sim/capsule_owners.hpp) only to the capsules this rank owns, from the samples of
  // their neighbours computed here from the positions (assign_control: the same bits as from the
  // jets their owners have); force_on() and pushed_points() are then every rank's (shared).
  // Collective when `owners` is distributed.
  void add(std::vector<Capsule>& capsules, const CapsuleOwners& owners = CapsuleOwners());

  // Of the last add(): the total |repulsive force| on each capsule
  // [mu shear rate a^2] (membrane and wall), and the number of control points pushed.
  const std::vector<double>& force_on() const { return force_on_; }
  long pushed_points() const { return pushed_; }

 private:
  struct Neighbour {
    int b;
    Vec3 shift;  // image of b [a]
  };
  void find_neighbours(const std::vector<Capsule>& capsules, const CapsuleOwners& owners);
  void sample_neighbours_of_owned(const std::vector<Capsule>& capsules, const CapsuleOwners& owners);
  double push_from_capsules(Capsule& cap, int a);
  double push_from_walls(Capsule& cap, int a);

  double strength_, range_, wall_range_;
  double Lx_, Lz_, wall_edge_;  // |y| beyond which the kernel would touch a wall [a]
  std::vector<SurfaceSamples> samples_;
  std::vector<Vec3> lo_, hi_;  // control-point boxes [a]
  std::vector<std::vector<Neighbour>> neighbours_;
  std::vector<std::vector<double>> area_;  // control-point areas [a^2]
  std::vector<double> force_on_;
  std::vector<long> pushed_of_;
  std::vector<char> wanted_;  // on slabs: another rank's capsule near one of this rank's
  long pushed_ = 0;
};

}  // namespace capsflow::sim
