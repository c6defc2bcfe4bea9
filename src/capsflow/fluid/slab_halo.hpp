#pragma once
// Levels of a field beyond a rank's slab (slab.hpp): what a stencil or a kernel that reaches past
// the slab reads (the immersed boundary's interpolation: its kernel spans ceil(half width) + 1
// levels on each side; the advection: one).
//
// A rank owns the levels of its cells for centre, x- and z-face fields, and the y-faces below its
// cells for y-face fields (the rank holding the top wall also its face Ny). The ghosted field of a
// rank holds the whole-field levels [first(), first() + levels()): its own levels and up to `below`
// and `above` more, clipped to the field; they are copied from their owners, which may be several
// ranks when slabs are thinner than the halo. Every call is collective.
#include <mpi.h>

#include <vector>

#include "capsflow/core/thread_share.hpp"
#include "capsflow/fluid/grid.hpp"
#include "capsflow/fluid/slab.hpp"

namespace capsflow::fluid {

class SlabHalo {
 public:
  // Throws ConfigError for negative halo sizes.
  SlabHalo(const Grid& grid, const Slab& slab, MPI_Comm comm, Location location, int below, int above);

  int first() const { return need_[slab_.rank].begin; }
  int levels() const { return need_[slab_.rank].end - need_[slab_.rank].begin; }
  std::size_t size() const { return grid_.plane() * static_cast<std::size_t>(levels()); }

  // ghosted (resized to size()) = the levels [first(), first() + levels()) of the whole field whose
  // slab parts the ranks pass as slab_field (slab_vector / slab_flow layout). Collective.
  void fill(const RealArray& slab_field, RealArray& ghosted) const;

 private:
  ItemRange owned(int q) const;  // whole-field levels rank q owns

  Grid grid_;
  Slab slab_;
  MPI_Comm comm_;
  Location location_;
  std::vector<ItemRange> need_;  // per rank: the levels its ghosted field holds
  mutable std::vector<MPI_Request> requests_;  // room for one send and one receive per rank: fill() allocates nothing
};

}  // namespace capsflow::fluid
