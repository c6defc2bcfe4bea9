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

// The flow rate per unit span of a slab field, bitwise diagnostics.hpp's flow_rate of the whole
// field (each level's sum on its owner, the levels added in order on every rank), for the held flow
// rate (flow_rate_control.hpp) in the step: the buffers are sized at construction. Collective.
class SlabFlowRate {
 public:
  SlabFlowRate(const Grid& g, const Slab& s, MPI_Comm comm);
  double of(const StaggeredVector& u) const;  // [shear rate a^2]

 private:
  Grid grid_;
  int nj_ = 0;
  MPI_Comm comm_;
  mutable std::vector<double> mine_, all_;
  std::vector<int> counts_, offsets_;
};

}  // namespace capsflow::fluid
