#pragma once
// The diagnostics of fluid.csv (diagnostics.hpp) of a flow held in slabs over MPI ranks
// (slab.hpp), bitwise those of the whole field: the per-level sums each rank takes of its own
// levels are gathered and added in level order, as on the whole grid; the largest divergence is a
// maximum (exact in any order). Collective; every rank gets the result.
#include <mpi.h>

#include "capsflow/fluid/base_flow.hpp"
#include "capsflow/fluid/diagnostics.hpp"
#include "capsflow/fluid/grid.hpp"
#include "capsflow/fluid/slab.hpp"

namespace capsflow::fluid {

FluidDiagnostics diagnose_slabs(const Grid& g, const Slab& s, MPI_Comm comm, const FlowField& f, const BaseFlow& base,
                                double t);

}  // namespace capsflow::fluid
