#include "capsflow/sim/indicator.hpp"

#include <algorithm>
#include <array>

#include "capsflow/core/mpi_session.hpp"
#include "capsflow/fluid/operators.hpp"
#include "capsflow/ib/transfer.hpp"
#include "capsflow/sim/face_lattices.hpp"

namespace capsflow::sim {

IndicatorBuilder::IndicatorBuilder(const fluid::Grid& grid, int threads, fluid::Planning planning, ib::Kernel kernel)
    : grid_(grid), kernel_(kernel), g_(grid), div_(grid.size(fluid::Location::centre), 0.0) {
  poisson_.emplace(grid, threads, planning);
  make_face_lattices(grid_, lattice_);
}

IndicatorBuilder::IndicatorBuilder(const fluid::Grid& grid, MPI_Comm comm, int threads, fluid::Planning planning,
                                   ib::Kernel kernel)
    : grid_(grid), kernel_(kernel), comm_(comm) {
  slab_poisson_.emplace(grid, comm, threads, planning);
  slab_ = slab_poisson_->slab();
  make_face_lattices(grid_, lattice_);
  transfer_.emplace(std::array<ib::Lattice, 3>{lattice_[0], lattice_[1], lattice_[2]}, kernel);
  // Own levels only; the y-faces' lattice holds the interior faces (its level j is face j + 1).
  transfer_->restrict_spreading_to({ib::LevelWindow{slab_.j0, slab_.nj}, ib::LevelWindow{slab_.j0 - 1, slab_.nj},
                                    ib::LevelWindow{slab_.j0, slab_.nj}});
  // Points whose kernels cannot reach these levels: their y weights only (the wall check).
  transfer_->restrict_locating_to_levels(-0.5 * grid.ly, grid.hy, slab_.j0, slab_.nj);
  g_ = fluid::slab_vector(grid, slab_);
  div_.assign(slab_.size(grid, fluid::Location::centre), 0.0);
  if (slab_.rank == 0) top_level_.assign(grid.plane(), 0.0);
}

void IndicatorBuilder::compute(const subdivision::SurfaceStencils& stencils, const std::vector<Vec3>& x,
                               fluid::RealArray& I, const std::string& what) {
  stencils.evaluate(x, jets_);
  compute(stencils, jets_, I, what);
}

void IndicatorBuilder::compute(const subdivision::SurfaceStencils& stencils,
                               const std::vector<subdivision::SurfaceJet>& jets, fluid::RealArray& I,
                               const std::string& what) {
  if (slab_poisson_) return compute_on_slabs(stencils, jets, I, what);
  const int np = stencils.point_count();
  points_.resize(static_cast<std::size_t>(np));
  values_.resize(static_cast<std::size_t>(np));
  std::fill(g_.x.begin(), g_.x.end(), 0.0);
  std::fill(g_.y.begin(), g_.y.end(), 0.0);
  std::fill(g_.z.begin(), g_.z.end(), 0.0);
  double* target[3] = {g_.x.data(), g_.y.data() + grid_.plane(), g_.z.data()};  // y: skip the bottom wall level
  for (int p = 0; p < np; ++p) points_[p] = jets[p].x;
  for (int d = 0; d < 3; ++d) {
    for (int p = 0; p < np; ++p) values_[p] = stencils.weight(p) * cross(jets[p].a1, jets[p].a2)[d];  // n dA
    ib::spread(lattice_[d], kernel_, points_, values_, target[d], what);
  }
  fluid::divergence(grid_, g_, div_);
  for (double& v : div_) v = -v;  // Lap I = -Div G (outward normals)
  poisson_->solve(div_, I);
  // I = 0 on the cell levels next to the walls (outside every capsule).
  double wall_mean = 0;
  const std::size_t plane = grid_.plane(), top = plane * static_cast<std::size_t>(grid_.ny - 1);
  for (std::size_t q = 0; q < plane; ++q) wall_mean += I[q] + I[top + q];
  wall_mean /= static_cast<double>(2 * plane);
  for (double& v : I) v -= wall_mean;
}

void IndicatorBuilder::compute_on_slabs(const subdivision::SurfaceStencils& stencils,
                                        const std::vector<subdivision::SurfaceJet>& jets, fluid::RealArray& I,
                                        const std::string& what) {
  const int np = stencils.point_count();
  points_.resize(static_cast<std::size_t>(np));
  normals_.resize(static_cast<std::size_t>(np));
  for (int p = 0; p < np; ++p) {
    points_[p] = jets[p].x;
    normals_[p] = stencils.weight(p) * cross(jets[p].a1, jets[p].a2);  // n dA
  }
  // G on this rank's levels from zero (the wall levels of g_.y are 0 from the construction), then
  // the face above its top cell from the next rank.
  const std::array<double, 3> zero{0.0, 0.0, 0.0};
  transfer_->locate_and_spread({&points_}, {what}, {&normals_}, {g_.x.data(), g_.y.data(), g_.z.data()}, zero);
  fluid::exchange_top_face(grid_, slab_, comm_, g_.y);
  if (slab_.nj > 0) fluid::divergence(fluid::slab_levels_grid(grid_, slab_), g_, div_);
  for (double& v : div_) v = -v;  // Lap I = -Div G (outward normals)
  slab_poisson_->solve(div_, I);
  const double wall_mean = wall_mean_on_slabs(I);
  for (double& v : I) v -= wall_mean;
}

// The mean of I over the bottom and the top cell levels, added as on the whole grid (both levels
// point by point), on the rank holding the bottom level, which the top level's rank sends it; then
// broadcast. Collective.
double IndicatorBuilder::wall_mean_on_slabs(const fluid::RealArray& I) {
  constexpr int kTopLevelTag = 17;
  const std::size_t plane = grid_.plane();
  int top_rank = 0;  // the rank whose cells include level Ny - 1
  while (slab_.levels_of(grid_, top_rank).end < grid_.ny) ++top_rank;
  const double* top = nullptr;
  if (slab_.rank == top_rank && top_rank != 0)
    mpi_check(MPI_Send(I.data() + static_cast<std::size_t>(slab_.nj - 1) * plane, static_cast<int>(plane), MPI_DOUBLE, 0,
                       kTopLevelTag, comm_),
              "MPI_Send (indicator: top level)");
  double wall_mean = 0;
  if (slab_.rank == 0) {
    if (top_rank == 0) {
      top = I.data() + static_cast<std::size_t>(grid_.ny - 1) * plane;
    } else {
      mpi_check(MPI_Recv(top_level_.data(), static_cast<int>(plane), MPI_DOUBLE, top_rank, kTopLevelTag, comm_,
                         MPI_STATUS_IGNORE),
                "MPI_Recv (indicator: top level)");
      top = top_level_.data();
    }
    for (std::size_t q = 0; q < plane; ++q) wall_mean += I[q] + top[q];
    wall_mean /= static_cast<double>(2 * plane);
  }
  mpi_check(MPI_Bcast(&wall_mean, 1, MPI_DOUBLE, 0, comm_), "MPI_Bcast (indicator: wall mean)");
  return wall_mean;
}

}  // namespace capsflow::sim
