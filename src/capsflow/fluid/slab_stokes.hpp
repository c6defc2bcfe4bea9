#pragma once
// The Stokes solve of stokes.hpp on a fluid cut into slabs of y-levels over MPI ranks (slab.hpp).
//
// The same discrete problem and the same per-mode arithmetic (mode_solver.hpp), so the result is
// the threaded solver's, level by level, for any number of ranks: bitwise with Planning::estimate
// when every level of every field starts 64-byte aligned, i.e. the x-z plane holds a multiple of 8
// points and the half spectrum a multiple of 4 modes (nx (nz/2 + 1)), as in every grid of capsflow's
// cases; otherwise FFTW may pick other codelets for a level whose alignment differs from the whole
// grid's, and the results agree to round-off. One solve:
//   1. each rank transforms its levels in x and z (f_x, f_y, f_z; one-level plans, fft.hpp);
//   2. one all-to-all of the three spectra together: rank s sends rank r its levels' stretch of r's
//      modes, so that r receives the whole y-lines of its modes as [level][mode] (the layout the
//      per-mode solves read, with the modes contiguous), from the ranks in level order;
//   3. the per-mode solves of its modes;
//   4. one all-to-all of u', v', w', p back, and the inverse transforms of its levels;
//   5. one halo exchange: the y-face above a slab's top cell is the next rank's first face.
// Why an MPI all-to-all and not FFTW-MPI's transpose: a transpose delivers [mode][level], which the
// per-mode solves (vectorised over contiguous modes) would need turned back, a strided shuffle of
// every value on every rank. Measured at 64^3 on one rank: the FFTW-MPI transposes and that
// shuffle took 16 ms per solve against 6 for the whole solve on one thread (docs/performance.md).
// The messages are described by MPI datatypes over the spectra and the y-lines themselves
// (MPI_Alltoallw), so no value is packed or unpacked by capsflow: at 128^3 on one rank, packing by
// hand cost 40 ms per solve of memory traffic against 75 ms for the whole threaded solve.
// The threads of a rank share its levels and its modes inside one parallel region; the all-to-alls
// run on the master thread between barriers (MPI_THREAD_FUNNELED, core/mpi_session.hpp).
//
// Every call here is collective over the communicator, also on ranks that hold no levels.
// Memory per rank: the factorisations of its modes (1/P of the whole), its levels' spectra and its
// modes' y-lines.
#include <mpi.h>

#include <cstddef>
#include <vector>

#include "capsflow/fluid/base_flow.hpp"
#include "capsflow/fluid/fft.hpp"
#include "capsflow/fluid/grid.hpp"
#include "capsflow/fluid/mode_solver.hpp"
#include "capsflow/fluid/slab.hpp"
#include "capsflow/fluid/slab_exchange.hpp"

namespace capsflow::fluid {

class SlabStokesSolver {
 public:
  // `grid` is the whole grid; this rank's part is slab(). Collective.
  SlabStokesSolver(const Grid& grid, StokesCoefficients c, MPI_Comm comm, int threads = 1,
                   Planning planning = Planning::measure);
  SlabStokesSolver(const SlabStokesSolver&) = delete;
  SlabStokesSolver& operator=(const SlabStokesSolver&) = delete;

  // As StokesSolver::solve_perturbation, on slab fields (slab_vector, slab_flow): f read (its top
  // y-face level is not: it belongs to the next rank or is the wall), u and p written, u's top
  // y-face level included.
  void solve_perturbation(const StaggeredVector& f, StaggeredVector& u, RealArray& p);
  // As StokesSolver::solve (alpha must be 0): the walls' part of u added.
  void solve(const StaggeredVector& f, FlowField& out, const BaseFlow& base = BaseFlow::shear());

  // The y-face above this rank's top cell from the next rank (0 at the top wall): after u's own
  // levels were set otherwise than by a solve (a restart). Collective.
  void exchange_top_face(StaggeredVector& u);

  // New coefficients (a Navier-Stokes step of another length): this rank's factorisations again.
  void set_coefficients(StokesCoefficients c) { modes_solver_.set_coefficients(c); }
  int threads() const { return threads_; }

  const Grid& grid() const { return grid_; }
  const Slab& slab() const { return slab_; }
  StokesCoefficients coefficients() const { return modes_solver_.coefficients(); }
  // Wall-clock seconds this rank spent in the all-to-alls and the halo exchange since it was made
  // (waiting for the other ranks included).
  double communication_seconds() const { return comm_seconds_; }
  std::size_t memory_bytes() const;

 private:
  void solve_in_one_region(const StaggeredVector& f, StaggeredVector& u, RealArray& p, const BaseFlow* walls);
  void describe_exchanges();
  void all_to_all(const TypedExchange& e, const Complex* send, Complex* receive);
  Complex* line(int component) { return lines_.data() + line_offset_[component]; }

  Grid grid_;
  MPI_Comm comm_;
  Slab slab_;
  int threads_;
  std::size_t modes_;
  ModeSolver modes_solver_;  // this rank's modes
  PlaneFft fft_;             // this rank's levels (centres and y-faces alike)
  std::size_t component_stride_;     // complex numbers from one component's spectra to the next (nj M, rounded up to 4)
  SpectralArray spectra_;            // this rank's levels' spectra: x, y, z, p, each [level][mode]
  SpectralArray lines_;              // this rank's modes' y-lines: u, v (Ny + 1 levels), w, p, each [level][local mode]
  std::size_t line_offset_[4];
  TypedExchange to_modes_, to_levels_;  // 3 components levels -> modes; 4 components back
  double comm_seconds_ = 0.0;
};

}  // namespace capsflow::fluid
