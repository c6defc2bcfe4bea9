#include "capsflow/fluid/slab_halo.hpp"

#include <algorithm>
#include <string>

#include "capsflow/core/error.hpp"
#include "capsflow/core/mpi_session.hpp"

namespace capsflow::fluid {
namespace {

constexpr int kHaloTag = 17;

ItemRange overlap(ItemRange a, ItemRange b) {
  const int begin = std::max(a.begin, b.begin), end = std::min(a.end, b.end);
  return {begin, std::max(begin, end)};
}

}  // namespace

SlabHalo::SlabHalo(const Grid& grid, const Slab& slab, MPI_Comm comm, Location location, int below, int above)
    : grid_(grid), slab_(slab), comm_(comm), location_(location) {
  if (below < 0 || above < 0)
    throw ConfigError("a slab halo needs non-negative sizes, not " + std::to_string(below) + " below and " +
                      std::to_string(above) + " above");
  const int all = grid.levels(location);
  need_.resize(slab.ranks);
  for (int q = 0; q < slab.ranks; ++q) {
    const ItemRange own = owned(q);
    need_[q] = own.begin == own.end ? own : ItemRange{std::max(0, own.begin - below), std::min(all, own.end + above)};
  }
  requests_.reserve(2 * static_cast<std::size_t>(slab.ranks));
}

ItemRange SlabHalo::owned(int q) const {
  const ItemRange cells = slab_.levels_of(grid_, q);
  // The top wall's y-face belongs to the rank whose cells reach it.
  const bool top_face = location_ == Location::y_face && cells.end == grid_.ny && cells.begin < cells.end;
  return {cells.begin, cells.end + (top_face ? 1 : 0)};
}

void SlabHalo::fill(const RealArray& slab_field, RealArray& ghosted) const {
  const std::size_t plane = grid_.plane();
  const int me = slab_.rank;
  const ItemRange mine = owned(me), need = need_[me];
  ghosted.resize(size());
  // A slab field's level l is the whole field's level j0 + l.
  auto in_slab = [&](int level) { return slab_field.data() + static_cast<std::size_t>(level - slab_.j0) * plane; };
  auto in_ghosted = [&](int level) { return ghosted.data() + static_cast<std::size_t>(level - need.begin) * plane; };
  std::vector<MPI_Request>& requests = requests_;
  requests.clear();
  for (int q = 0; q < slab_.ranks; ++q) {
    if (q == me) continue;
    const ItemRange from_q = overlap(owned(q), need);
    if (from_q.begin < from_q.end) {
      requests.emplace_back();
      mpi_check(MPI_Irecv(in_ghosted(from_q.begin), static_cast<int>((from_q.end - from_q.begin) * plane), MPI_DOUBLE, q,
                          kHaloTag, comm_, &requests.back()),
                "MPI_Irecv (slab halo)");
    }
    const ItemRange to_q = overlap(mine, need_[q]);
    if (to_q.begin < to_q.end) {
      requests.emplace_back();
      mpi_check(MPI_Isend(in_slab(to_q.begin), static_cast<int>((to_q.end - to_q.begin) * plane), MPI_DOUBLE, q,
                          kHaloTag, comm_, &requests.back()),
                "MPI_Isend (slab halo)");
    }
  }
  const ItemRange own_part = overlap(mine, need);
  if (own_part.begin < own_part.end) std::copy(in_slab(own_part.begin), in_slab(own_part.end), in_ghosted(own_part.begin));
  mpi_check(MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE), "MPI_Waitall (slab halo)");
}

}  // namespace capsflow::fluid
