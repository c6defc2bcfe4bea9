#pragma once
// Which MPI rank does a capsule's work (issue #16: capsules owned by ranks).
//
// On MPI slabs (sim/slab_coupling.hpp) every rank holds every capsule's control points, and they
// stay the same bits on every rank: each rank advances every marker from the same velocities. What
// costs is the per-capsule work of a step, and that is done by one rank only, the capsule's owner:
// its membrane forces and volume, its contact pushes (sim/repulsion.hpp), its displacements by the
// separation (sim/separation.hpp) and its volume correction (sim/volume_correction.hpp). The owner
// is the rank whose slab holds the level of the capsule's control-point centroid,
//     owner = floor((y_c + Ly/2) / h_y) / (levels per rank),
// decided afresh at every sub-step from the (replicated) positions, so a capsule whose centroid
// crosses into another slab is that slab's rank's from the next sub-step on, with nothing to move.
//
// The owners' results reach the other ranks by share(): every rank writes the values of the
// capsules it owns and -0.0 for the others, and one MPI_Allreduce (sum) gives every rank the
// owner's bits (x + (-0) = x for every x, also +-0, in any order of the sum: the trick of the
// markers' velocities in slab_coupling.cpp). So every result is bitwise that of one process doing
// all the work, for any number of ranks; the per-capsule work divides by P.
//
// What is still on every rank: the control points themselves (3 doubles per marker), their
// limit-surface samples where a neighbour's contact needs them (computed from the positions, not
// sent), the kernel weights, and the advance. Without a communicator (one process) every capsule
// is this process's and share() does nothing.
#include <mpi.h>

#include <exception>
#include <initializer_list>
#include <vector>

#include "capsflow/core/vec3.hpp"
#include "capsflow/fluid/grid.hpp"
#include "capsflow/sim/capsule.hpp"

namespace capsflow::sim {

class CapsuleOwners {
 public:
  CapsuleOwners() = default;  // one process: every capsule is its own
  // The slabs of `comm` on `grid` (fluid::Slab's blocks of levels).
  CapsuleOwners(const fluid::Grid& grid, MPI_Comm comm);

  // Whether the work is split over more than one rank.
  bool distributed() const { return ranks_ > 1; }
  // The owners of the capsules at their current positions (the same on every rank).
  void assign(const std::vector<Capsule>& capsules);
  bool mine(std::size_t c) const { return ranks_ <= 1 || owner_[c] == rank_; }
  int owner(std::size_t c) const { return ranks_ <= 1 ? 0 : owner_[c]; }
  // The rank that owns a centroid at height y [a] (the levels are the slabs', clamped to the grid).
  int owner_of_height(double y) const;
  // Capsules this rank owns since the last assign().
  int owned() const;

  // Every capsule's owner's values on every rank: for each capsule c, the points of
  // `points_of(c)` (a std::vector<Vec3>*, or nullptr for a capsule that has none to share: the same
  // on every rank) and the c-th entry of each of `values` (per-capsule arrays). Collective.
  template <class PointsOf>
  void share(PointsOf&& points_of, std::initializer_list<std::vector<double>*> values = {}) const;
  // The smallest of the ranks' `value`s, the number of the ranks' `count`s, whether any rank's
  // `flag` is set (flags: per capsule 0 or 1, or'ed across the ranks). Collective.
  double min(double value) const;
  long sum(long count) const;
  void combine_flags(std::vector<char>& flags) const;

  // errors[c]: what the owner of capsule c caught in its work on c (or nothing). Throws, on every
  // rank alike, the error of the first capsule that has one: on its owner the error itself, on the
  // others a NumericalError with its message when it is one (an unstable step: every rank then
  // takes part in the retry), else an Error of its category. Clears what it throws. Collective
  // when distributed; one process rethrows errors in capsule order.
  void throw_first(std::vector<std::exception_ptr>& errors) const;

 private:
  void reduce(std::vector<double>& buffer) const;

  MPI_Comm comm_ = MPI_COMM_NULL;
  int ranks_ = 1, rank_ = 0;
  int ny_ = 1, level_block_ = 1;
  double ly_ = 1, hy_ = 1;
  std::vector<int> owner_;
  mutable std::vector<double> buffer_;  // share()'s, sized once for every marker and value
};

template <class PointsOf>
void CapsuleOwners::share(PointsOf&& points_of, std::initializer_list<std::vector<double>*> values) const {
  if (!distributed()) return;
  const std::size_t n = owner_.size();
  std::size_t size = 0;
  for (std::size_t c = 0; c < n; ++c)
    if (const std::vector<Vec3>* p = points_of(c)) size += 3 * p->size();
  size += n * values.size();
  buffer_.resize(size);  // within the capacity reserved at the first call for every marker
  std::size_t k = 0;
  for (std::size_t c = 0; c < n; ++c) {
    const std::vector<Vec3>* p = points_of(c);
    if (!p) continue;
    const bool own = mine(c);
    for (const Vec3& v : *p)
      for (int d = 0; d < 3; ++d) buffer_[k++] = own ? v[d] : -0.0;
  }
  for (const std::vector<double>* v : values)
    for (std::size_t c = 0; c < n; ++c) buffer_[k++] = mine(c) ? (*v)[c] : -0.0;
  reduce(buffer_);
  k = 0;
  for (std::size_t c = 0; c < n; ++c) {
    std::vector<Vec3>* p = points_of(c);
    if (!p) continue;
    for (Vec3& v : *p) {
      v = Vec3{buffer_[k], buffer_[k + 1], buffer_[k + 2]};
      k += 3;
    }
  }
  for (std::vector<double>* v : values)
    for (std::size_t c = 0; c < n; ++c) (*v)[c] = buffer_[k++];
}

}  // namespace capsflow::sim
