#pragma once
// One all-to-all between the ranks of a slab split (slab.hpp), described by one MPI datatype per
// rank for what goes to it and one for what comes from it (MPI_Alltoallw): the transposes of the
// slab solvers (slab_stokes.hpp, slab_poisson.hpp) between a rank's levels and its modes' y-lines.
// Each type carries its own displacement (MPI_Aint: beyond int's 2 GB), so the displacements
// passed to MPI are 0, and no value is packed by capsflow. A rank with nothing for q sends it no
// element (count 0; MPI_DOUBLE stands in for the type). The types are freed with the exchange.
#include <mpi.h>

#include <cstddef>
#include <functional>
#include <vector>

#include "capsflow/fluid/fft.hpp"
#include "capsflow/fluid/grid.hpp"
#include "capsflow/fluid/slab.hpp"

namespace capsflow::fluid {

// The datatypes of the transposes, for the blocks of `components` fields (committed; null when
// empty). levels_type: in this rank's spectra, each component's block of [level][mode] (`modes` a
// level) at c * component_stride complex numbers, the stretch of rank q's modes on each level.
// lines_type: in this rank's modes' y-lines ([level][local mode], component c's lines at
// line_offset[c] complex numbers), rank q's levels.
MPI_Datatype slab_levels_type(const Slab& s, std::size_t modes, int components, std::size_t component_stride, int q);
MPI_Datatype slab_lines_type(const Grid& g, const Slab& s, int components, const std::size_t* line_offset, int q);

class TypedExchange {
 public:
  // type(q): a committed datatype of what goes to (send) or comes from (receive) rank q, or
  // MPI_DATATYPE_NULL for nothing.
  using TypeOf = std::function<MPI_Datatype(int q)>;
  TypedExchange() = default;
  TypedExchange(int ranks, const TypeOf& send, const TypeOf& receive);
  ~TypedExchange();
  TypedExchange(const TypedExchange&) = delete;
  TypedExchange& operator=(const TypedExchange&) = delete;
  TypedExchange(TypedExchange&& o) noexcept;
  TypedExchange& operator=(TypedExchange&& o) noexcept;

  // The all-to-all from `send` into `receive` (the buffers the types were described over). Collective.
  void run(const void* send, void* receive, MPI_Comm comm, const char* what) const;

 private:
  void release();
  std::vector<int> send_count_, receive_count_, zero_;
  std::vector<MPI_Datatype> send_type_, receive_type_;
};

}  // namespace capsflow::fluid
