#pragma once
// Kinematic non-overlap: a smallest gap between membranes, and between control points and the
// walls' kernel layer, enforced by displacement after each step's marker advance
// (docs/suspension.md, "Corrections").
//
// Why: the contact repulsion (sim/repulsion.hpp) is a bounded force acting from the control
// points; in the 74-cell suspension pressed pairs closed their gap steadily (0.22 a to 0.03 a in
// 29 shear times) and finally overlapped, with any strength or time step tried. A constraint on
// positions cannot be overpowered and adds no stiffness to the explicit step, so it does not
// shorten the time step. It is what spectral boundary-integral codes of red-cell suspensions do
// (Zhao & Freund: surface points closer than eps to another cell are moved apart by (eps - d)/2
// along the normal, in a few sweeps).
//
// The gap is measured between limit surfaces, not control points: each capsule is sampled at its
// quadrature points (position p_q, outward normal), binned (sim/contact.hpp), and the gap of p_q
// of capsule A to capsule B is d = (p_q - q) . n_q, q the nearest sample of B (periodic images in
// x and z included). Every sample with d < min_gap wants to move by
//     dp_q = (min_gap - d)/2 n_q
// (B's samples facing A want the opposite half). The limit surface is linear in the control
// points, p_q = sum_I w_qI x_I (w_qI >= 0, summing to 1, the position weights of the stencils), so
// the wanted sample displacements are carried to the control points by the same weights,
//     dx_I = sum_q w_qI dp_q / sum_q w_qI   (sums over all samples of the capsule),
// which moves a patch of samples that all want dp by exactly dp inside the patch and less at its
// edge; the next sweep re-samples the moved capsules and measures again. Control points closer
// than wall_gap to the layer 2 h_y at a wall (the markers the kernel must keep out of it,
// ib/transfer.cpp) are moved straight back to wall_gap.
//
// Beyond min_gap (and wall_gap) nothing is changed, bit for bit. Each capsule's displacement
// is computed from the samples of the sweep's start (Jacobi) by one thread: the result is the
// same for any thread count. The displacement is recorded per capsule as the cumulative
// displacement of its control-point centroid (capsules.csv contact_shift), to be compared with
// the diffusive displacements it could contaminate.
#include <vector>

#include "capsflow/config/config.hpp"
#include "capsflow/core/vec3.hpp"
#include "capsflow/sim/capsule.hpp"
#include "capsflow/sim/capsule_owners.hpp"
#include "capsflow/sim/contact.hpp"

namespace capsflow::sim {

// The gaps [a] the configuration gives at smallest grid spacing h: min_gap "auto" = h/2,
// wall_gap "auto" = min_gap.
struct SeparationGaps {
  double min_gap, wall_gap;
};
SeparationGaps separation_gaps(const config::CorrectionConfig& cfg, double h);

class Separation {
 public:
  // `wall_layer`: thickness of the layer at each wall the kernel may not enter (2 h_y) [a].
  Separation(const config::CorrectionConfig& cfg, double h, double Lx, double Ly, double Lz, double wall_layer);

  bool active() const { return min_gap_ > 0 || wall_gap_ > 0; }
  double min_gap() const { return min_gap_; }
  double wall_gap() const { return wall_gap_; }

  // Moves the control points of every capsule that is too close to another or to a wall.
  // On MPI slabs (sim/capsule_owners.hpp) each rank finds the displacements of the capsules it
  // owns; after each sweep the owners' displacements are shared and every rank moves every capsule
  // alike, so the positions stay the same bits on every rank and those of one process. Collective
  // when `owners` is distributed.
  void apply(std::vector<Capsule>& capsules, const CapsuleOwners& owners = CapsuleOwners());

  // Of the last apply(): control points moved, sweeps done, and the smallest membrane gap
  // measured in its last sweep (min_gap when none was closer) [a].
  long moved_points() const { return moved_; }
  int sweeps_done() const { return sweeps_done_; }
  double last_smallest_gap() const { return smallest_gap_; }
  // Cumulative displacement of each capsule's control-point centroid [a].
  const std::vector<Vec3>& cumulative_shift() const { return shift_; }
  void set_cumulative_shift(std::vector<Vec3> s) { shift_ = std::move(s); }

 private:
  struct Neighbour {
    int b;
    Vec3 shift;  // image of b [a]
  };
  void size_buffers(const std::vector<Capsule>& capsules);
  void sample(const Capsule& cap, int a);
  bool wanted_displacement(const Capsule& cap, int a);
  void find_candidates(const std::vector<Capsule>& capsules);
  void find_neighbours(int n, const CapsuleOwners& owners);

  double min_gap_, wall_gap_;
  int sweeps_;
  double Lx_, Lz_, wall_edge_;  // |y| beyond which the kernel would touch a wall [a]
  std::vector<SurfaceSamples> samples_;
  std::vector<std::vector<double>> weight_sum_;  // per capsule and control point: sum_q w_qI
  std::vector<std::vector<Vec3>> dp_, dx_;       // per capsule: sample and control-point displacements
  std::vector<std::vector<Neighbour>> neighbours_;
  std::vector<Vec3> lo_, hi_;                // control-point boxes [a]
  std::vector<char> near_, stale_, moving_;  // may touch another; samples to re-evaluate; moves this sweep
  std::vector<double> smallest_of_;
  std::vector<long> moved_of_;
  std::vector<Vec3> shift_;
  long moved_ = 0;
  int sweeps_done_ = 0;
  double smallest_gap_ = 0;
};

}  // namespace capsflow::sim
