#pragma once
// What a fluid snapshot holds (io::FieldSnapshot): the velocity and vorticity at the cell centres
// (fluid/centre_fields.hpp), the pressure and the viscosity mu (1 outside the capsules, lambda
// inside; 1 everywhere at lambda = 1), in the whole box or on the shear plane z = 0 through the box
// centre (the plane z = Lz/2 of the paper), in the order of the snapshot (x fastest).
//
// On MPI slabs (issue #16) each rank samples its own cell levels: the vorticity's y-differences
// read one level beyond them, which come from the neighbouring ranks (fluid::SlabHalo), and the
// arithmetic is that of the whole grid on the slab's levels with that halo (the halo's own
// values, whose differences would need a level more, are not kept). So a snapshot written by the
// ranks together (io::write_field_file) holds the bits of one process's.
#include <mpi.h>

#include <optional>
#include <utility>

#include "capsflow/config/config.hpp"
#include "capsflow/fluid/base_flow.hpp"
#include "capsflow/fluid/centre_fields.hpp"
#include "capsflow/fluid/grid.hpp"
#include "capsflow/fluid/slab.hpp"
#include "capsflow/fluid/slab_halo.hpp"
#include "capsflow/io/field_series.hpp"

namespace capsflow::sim {

using config::FieldRegion;  // volume or shear_plane ([output] fields)

class FieldSampler {
 public:
  FieldSampler(const fluid::Grid& grid, const fluid::BaseFlow& base, FieldRegion region);

  // The snapshot of the whole flow; `viscosity_centres`: mu at the cell centres (grid order).
  io::FieldSnapshot sample(const fluid::FlowField& flow, const fluid::RealArray& viscosity_centres);
  // This rank's rows of the snapshot of the flow whose slab parts (fluid::slab_flow layout) the
  // ranks of `comm` pass; the viscosity mu at the centres of this rank's levels with one halo level
  // on each side (fluid::SlabHalo of the centres, 1 and 1: sim/slab_coupling.hpp's), or 1 without
  // one. Collective (the halo's exchange).
  io::FieldSnapshot sample_slab(const fluid::Slab& slab, MPI_Comm comm, const fluid::FlowField& part,
                                const fluid::RealArray* viscosity_ghosted = nullptr);

 private:
  // Shape, origin and spacing; with `rows` (first, count) a part of the y-rows.
  io::FieldSnapshot frame(std::optional<std::pair<std::size_t, std::size_t>> rows) const;
  // A centre field of `g` in the order of the snapshot, its cell levels [from, from + count).
  std::vector<double> layout(const fluid::Grid& g, const fluid::RealArray& f, int from, int count) const;
  std::vector<double> layout(const fluid::Grid& g, const fluid::CentreVector& v, int from, int count) const;

  fluid::Grid grid_;
  fluid::BaseFlow base_;  // the wall speeds of the vorticity next to a wall
  FieldRegion region_;
  fluid::CentreVector velocity_, vorticity_;  // scratch, reused between samples
  // On slabs: the halos of the four fields and the ghosted flow they fill (made at the first sample).
  struct Halos {
    fluid::SlabHalo x, y, z, p;
  };
  std::optional<Halos> halos_;
  fluid::FlowField ghosted_;
  fluid::RealArray unit_viscosity_;
};

}  // namespace capsflow::sim
