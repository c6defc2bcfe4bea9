#pragma once
// Near-contact and overlap between capsules: the smallest membrane-to-membrane
// gap of every pair of capsules that are close, periodic images in x and z
// included (docs/pairs.md, "Contact detection").
//
// Each capsule's limit surface is sampled at its quadrature points (position
// p and outward unit normal n; one point per element with the barycentre
// rule). The gap seen from a sample p of capsule A is the signed distance of p
// to the tangent plane of the nearest sample q of capsule B,
//     d_B(p) = (p - q) . n_q,
// negative when p lies inside B (overlap). The pair's gap is the smallest
// d over the samples of A against B and of B against A. Sampling error: let rho
// be the covering radius of the samples (the farthest a surface point is from
// a sample; e / sqrt(3) for barycentres of elements of edge e: 0.087 a for
// 1280 elements on a unit sphere, 0.043 a for 5120) and R the radius of
// curvature. The nearest sample q lies up to rho beside the foot of p, and the
// tangent plane there underestimates the distance by up to rho^2 / (2R); the
// sample p itself lies up to rho beside the true closest point, where the
// surfaces are farther apart by up to rho^2 / R (two convex surfaces of radius
// R). So the measured gap is within [g - rho^2/(2R), g + rho^2/R] of the true
// gap g: 0.004 to 0.008 a at 1280 elements, 0.001 to 0.002 a at 5120, both
// far below the grid spacing the flow between the membranes needs. An
// overlap is detected once it is deeper than about rho^2 / R. The inside test
// by the nearest sample's normal holds for overlaps shallower than the local
// radius of curvature; checked often enough, an overlap is caught at its start.
//
// Cost: O(N) in the number of capsules N for a bounded number of neighbours.
// Pairs are pruned by axis-aligned bounding boxes (N^2 box tests, a few
// thousand for the paper's 74 cells: negligible); the samples of each
// capsule are binned once per check, and a sample is only tested against the
// other capsule when it lies within `range` of that capsule's box.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "capsflow/core/vec3.hpp"
#include "capsflow/sim/capsule.hpp"
#include "capsflow/subdivision/limit_evaluation.hpp"
#include "capsflow/subdivision/stencils.hpp"

namespace capsflow::sim {

// Limit-surface samples of one capsule, binned for nearest-sample queries.
struct SurfaceSamples {
  std::vector<Vec3> x, n;  // positions [a], outward unit normals
  Vec3 lo, hi;             // bounding box of x [a]
  // Uniform bins of edge `bin` over the box; bin_start has one entry more
  // than there are bins; bin_points lists sample indices bin by bin.
  double bin = 1;
  int nb[3] = {1, 1, 1};
  std::vector<int> bin_start, bin_points;

  // Fills from limit-surface jets (positions and a1 x a2) and bins the points.
  void assign(const subdivision::SurfaceStencils& stencils, const std::vector<subdivision::SurfaceJet>& jets);
  // The same from the control points `x` (SurfaceStencils::evaluate_point_first: the position and
  // first-derivative weights only): bitwise what assign() gives from the jets of x.
  void assign_control(const subdivision::SurfaceStencils& stencils, const std::vector<Vec3>& x);
  // Box and bins from x as it is (filled by the caller), for samples covering `area` [a^2].
  void bin_samples(double area);
  // The sample nearest to p within distance `reach` [a]; -1 if none. `dist2`: its squared distance.
  int nearest(const Vec3& p, double reach, double& dist2) const;
  // The signed gap d = (p - q) . n_q of p to the tangent plane of its nearest sample q (< 0:
  // p inside), for p within `range` of the box and q within `reach` of p; returns q, or -1.
  int tangent_gap(const Vec3& p, double range, double reach, double& d) const;

  std::vector<int> scratch_;  // bin fill counters, kept to avoid reallocation
};

// The gap of capsules a < b at the image of b shifted by `shift` [a]
// (a multiple of Lx along x and of Lz along z). gap < 0: overlap.
struct ContactPair {
  int a = 0, b = 0;
  double gap = 0;  // [a]
  Vec3 where;      // sample of the smallest gap (on a or b, b unshifted) [a]
  Vec3 shift;      // image of b [a]
};

// Distance between two axis-aligned boxes, the second shifted [a] (0 if they overlap).
double box_distance(const Vec3& lo_a, const Vec3& hi_a, const Vec3& lo_b, const Vec3& hi_b, const Vec3& shift);

// Calls visit(shift) for each periodic image b + shift of box b (shift a multiple of Lx along x
// and of Lz along z) that comes within `range` [a] of box a: the image of b's centre nearest to
// a's and its eight neighbours, so that boxes straddling a period are covered. Positions are
// never wrapped (capsules travel many periods in a long run), hence the nearest image first.
// The neighbour lists of the repulsion and the separation are sized once for this many entries
// (capsule images within range of a box: 10 to 30 in a dense suspension), so that a step does not
// allocate when a cell meets more neighbours than before; beyond it a list grows as usual.
inline std::size_t neighbour_list_capacity(std::size_t capsules) { return std::min<std::size_t>(9 * capsules, 64); }

template <class Visit>
void for_each_close_image(const Vec3& lo_a, const Vec3& hi_a, const Vec3& lo_b, const Vec3& hi_b, double Lx, double Lz,
                          double range, Visit&& visit) {
  const Vec3 d = 0.5 * (lo_b + hi_b) - 0.5 * (lo_a + hi_a);
  const double kx0 = -std::round(d.x / Lx), kz0 = -std::round(d.z / Lz);
  for (int kx = -1; kx <= 1; ++kx)
    for (int kz = -1; kz <= 1; ++kz) {
      const Vec3 shift{(kx0 + kx) * Lx, 0.0, (kz0 + kz) * Lz};
      if (box_distance(lo_a, hi_a, lo_b, hi_b, shift) < range) visit(shift);
    }
}

// Smallest signed gap between a and the image b + shift, counting only
// samples within `range` [a] of the other surface; false if there is none.
bool pair_gap(const SurfaceSamples& a, const SurfaceSamples& b, const Vec3& shift, double range, double& gap,
              Vec3& where);

// Measures the gaps of all capsule pairs whose surfaces come within `range`
// of each other, nearest periodic image in x (period Lx) and z (period Lz).
// Keeps its buffers between calls; no allocation once they have grown.
class ContactFinder {
 public:
  ContactFinder(double Lx, double Lz, double range) : Lx_(Lx), Lz_(Lz), range_(range) {}
  // Pairs with a gap below `range`, ordered by (a, b); one entry per pair (its closest image).
  // Threaded over capsules (the samples) and over a (the pairs (a, b > a)); the same pairs for
  // any thread count.
  const std::vector<ContactPair>& measure(const std::vector<Capsule>& capsules);
  const std::vector<SurfaceSamples>& samples() const { return samples_; }
  double range() const { return range_; }

 private:
  double Lx_, Lz_, range_;
  std::vector<SurfaceSamples> samples_;
  std::vector<std::vector<subdivision::SurfaceJet>> jets_;  // per thread: scratch
  std::vector<std::vector<ContactPair>> pairs_of_;          // per capsule a: its pairs (a, b > a)
  std::vector<ContactPair> pairs_;
};

}  // namespace capsflow::sim
