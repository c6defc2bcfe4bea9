#pragma once
// The indicator field of one capsule at the cell centres: I = 1 inside, 0 outside, smoothed over
// the width of the immersed-boundary kernel (front tracking, Tryggvason et al. 2001; the paper uses
// a viscosity ratio without giving its indicator, docs/method.md §10). For the inside Omega with outward normal n, Grad I = -n delta_S, so
//   Lap_h I = -Div_h G,   G = sum_q n_q dA_q D_h(x - x_q),
// with G spread by the force kernel onto the three face grids from the limit-surface quadrature
// points (n dA = w_q a1 x a2, subdivision/stencils.hpp) and Lap_h inverted by fluid::NeumannPoisson
// (x, z periodic, dI/dy = 0 at the walls). G vanishes on the wall faces, so sum(Div_h G) = 0 and
// the Neumann problem is solvable. The free constant is fixed by I = 0 on the two cell levels next
// to the walls (their mean is subtracted): capsules stay at least a kernel half-width (2h) from
// the walls, so those cells are outside every capsule.
//
// Accuracy (tests/sim/indicator_test.cpp, box 8a, 32^3 and 64^3): the sum of I h^3 is the
// limit-surface volume to round-off for the sphere (it equals (1/3) sum x_q . n_q dA_q, since the
// kernel reproduces linear functions) and to 2.3e-4 for the biconcave cell at 1280 elements
// (5.4e-5 at 5120: a surface-quadrature effect, the same at both grids); I is within 1e-3 of 1
// at a sphere's centre and below 3.2e-3 in magnitude beyond 2h outside. The raw I over- and
// undershoots by up to 0.3 % next to the surface (G is not exactly a discrete gradient), which
// the caller may clip (sim/simulation.cpp does).
// All buffers are allocated in the constructor; compute() allocates nothing after its first call
// for a given surface (the jet and point scratch keep their capacity).
//
// On MPI slabs (fluid/slab.hpp; issue #16) each rank builds I on its own centre levels: it spreads
// the normals of every quadrature point onto its own face levels (ib::MarkerTransfer with level
// windows, the same sums as ib::spread), takes the y-face above its top cell from the next rank for
// the divergence, and solves with fluid::SlabNeumannPoisson; the wall levels' mean is added on the
// rank holding the bottom level, in the whole grid's order, and broadcast. So I is the whole grid's
// bit for bit under the conditions of fluid/slab_stokes.hpp. Every call is then collective.
#include <mpi.h>

#include <optional>
#include <string>
#include <vector>

#include "capsflow/core/vec3.hpp"
#include "capsflow/fluid/grid.hpp"
#include "capsflow/fluid/poisson.hpp"
#include "capsflow/fluid/slab.hpp"
#include "capsflow/fluid/slab_poisson.hpp"
#include "capsflow/ib/kernels.hpp"
#include "capsflow/ib/lattice.hpp"
#include "capsflow/ib/marker_transfer.hpp"
#include "capsflow/subdivision/stencils.hpp"

namespace capsflow::sim {

class IndicatorBuilder {
 public:
  // `kernel`: the coupling's delta function ([ib] kernel), with which the normals are spread.
  IndicatorBuilder(const fluid::Grid& grid, int threads = 1, fluid::Planning planning = fluid::Planning::estimate,
                   ib::Kernel kernel = ib::Kernel::peskin4);
  // On the slabs of `comm`: I on this rank's centre levels (fluid::Slab::of(grid, comm)). Collective.
  IndicatorBuilder(const fluid::Grid& grid, MPI_Comm comm, int threads, fluid::Planning planning, ib::Kernel kernel);

  // I (a centre field, sized by the caller) of the limit surface with control points x.
  // `what` names the markers in the error thrown when a kernel would reach into a wall.
  void compute(const subdivision::SurfaceStencils& stencils, const std::vector<Vec3>& x, fluid::RealArray& I,
               const std::string& what = "capsule quadrature point");
  // The same from surface jets already evaluated at the quadrature points (the
  // membrane forces evaluate them each step; the time loop reuses those).
  void compute(const subdivision::SurfaceStencils& stencils, const std::vector<subdivision::SurfaceJet>& jets,
               fluid::RealArray& I, const std::string& what = "capsule quadrature point");

 private:
  void compute_on_slabs(const subdivision::SurfaceStencils& stencils, const std::vector<subdivision::SurfaceJet>& jets,
                        fluid::RealArray& I, const std::string& what);
  double wall_mean_on_slabs(const fluid::RealArray& I);

  fluid::Grid grid_;
  ib::Kernel kernel_;
  ib::Lattice lattice_[3];
  std::optional<fluid::NeumannPoisson> poisson_;          // whole grid
  std::optional<fluid::SlabNeumannPoisson> slab_poisson_;  // or slabs
  std::optional<ib::MarkerTransfer> transfer_;            // slabs: the spreading onto this rank's levels
  fluid::Slab slab_;
  MPI_Comm comm_ = MPI_COMM_NULL;
  std::vector<Vec3> normals_;     // slabs: n dA per quadrature point
  fluid::RealArray top_level_;    // slabs: the top cell level, on the rank holding the bottom one
  fluid::StaggeredVector g_;  // area-weighted normals spread to the faces [1/a]
  fluid::RealArray div_;      // -Div_h G at the centres [1/a^2]
  std::vector<subdivision::SurfaceJet> jets_;
  std::vector<Vec3> points_;
  std::vector<double> values_;
};

}  // namespace capsflow::sim
