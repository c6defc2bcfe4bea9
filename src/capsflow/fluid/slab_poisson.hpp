#pragma once
// The Neumann Poisson problem of poisson.hpp on a fluid cut into slabs of y-levels over MPI ranks
// (slab.hpp): what the indicator of a capsule with a viscosity contrast needs on slabs
// (sim/indicator.hpp; issue #16).
//
// One solve, as the Stokes solve of slab_stokes.hpp with one component:
//   1. each rank transforms its centre levels in x and z and scales them as poisson.hpp does;
//   2. one all-to-all (fluid/slab_exchange.hpp) gives each rank the whole y-lines of its modes;
//   3. the tridiagonal y-solves of its modes (poisson.hpp's systems, neumann_systems), and on the
//      rank holding the mean mode its integration from the bottom wall;
//   4. the all-to-all back, and the inverse transforms of its levels.
// The same arithmetic per mode and per level as the whole grid's, so phi is the whole grid's bit for
// bit under the alignment conditions of slab_stokes.hpp (else to round-off). Every call is
// collective, also on ranks that hold no levels. Memory per rank: its levels' spectra, its modes'
// lines and factorisations.
#include <mpi.h>

#include <cstddef>
#include <vector>

#include "capsflow/fluid/banded.hpp"
#include "capsflow/fluid/fft.hpp"
#include "capsflow/fluid/grid.hpp"
#include "capsflow/fluid/slab.hpp"
#include "capsflow/fluid/slab_exchange.hpp"

namespace capsflow::fluid {

class SlabNeumannPoisson {
 public:
  // `grid` is the whole grid; this rank's part is slab(). Collective.
  SlabNeumannPoisson(const Grid& grid, MPI_Comm comm, int threads = 1, Planning planning = Planning::measure);

  // rhs and phi: this rank's centre levels (slab layout; they may not alias). As NeumannPoisson::
  // solve: phi is 0 in the mean over the bottom level. Collective.
  void solve(const RealArray& rhs, RealArray& phi);

  const Slab& slab() const { return slab_; }
  MPI_Comm communicator() const { return comm_; }
  // Wall-clock seconds in the all-to-alls since it was made (waiting for the others included).
  double communication_seconds() const { return comm_seconds_; }

 private:
  Grid grid_;
  MPI_Comm comm_;
  Slab slab_;
  int threads_;
  std::size_t modes_;
  PlaneFft fft_;              // this rank's levels
  SpectralArray spectra_;     // [level][mode], this rank's levels
  SpectralArray lines_;       // [level][local mode], this rank's modes, Ny levels
  BatchedTridiagonal a_;      // this rank's modes
  std::vector<double> mean_rhs_;  // the rank holding mode 0: plane means of r per level
  TypedExchange to_modes_, to_levels_;
  double comm_seconds_ = 0;
};

}  // namespace capsflow::fluid
