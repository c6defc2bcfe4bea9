#include "capsflow/fluid/slab_exchange.hpp"

#include <utility>

#include "capsflow/core/mpi_session.hpp"

namespace capsflow::fluid {

// Per component a vector of equal blocks at the stride of a level, the components at their
// offsets, all displaced to q's first mode.
MPI_Datatype slab_levels_type(const Slab& s, std::size_t modes, int components, std::size_t component_stride, int q) {
  const ItemRange mine = s.modes_of(modes, q);
  const int nm_q = mine.end - mine.begin;
  if (s.nj == 0 || nm_q == 0) return MPI_DATATYPE_NULL;
  const auto complex_bytes = static_cast<MPI_Aint>(sizeof(Complex));
  MPI_Datatype rows = MPI_DATATYPE_NULL, placed = MPI_DATATYPE_NULL;
  mpi_check(MPI_Type_create_hvector(s.nj, 2 * nm_q, static_cast<MPI_Aint>(modes) * complex_bytes, MPI_DOUBLE, &rows),
            "MPI_Type_create_hvector (slab levels)");
  std::vector<int> one(components, 1);
  std::vector<MPI_Aint> at(components);
  for (int c = 0; c < components; ++c)
    at[c] = (static_cast<MPI_Aint>(c) * static_cast<MPI_Aint>(component_stride) + mine.begin) * complex_bytes;
  mpi_check(MPI_Type_create_hindexed(components, one.data(), at.data(), rows, &placed),
            "MPI_Type_create_hindexed (slab levels)");
  MPI_Type_free(&rows);
  mpi_check(MPI_Type_commit(&placed), "MPI_Type_commit");
  return placed;
}

// One contiguous block of q's levels x this rank's modes per component.
MPI_Datatype slab_lines_type(const Grid& g, const Slab& s, int components, const std::size_t* line_offset, int q) {
  const ItemRange levels = s.levels_of(g, q);
  const int nj_q = levels.end - levels.begin;
  if (s.nm == 0 || nj_q == 0) return MPI_DATATYPE_NULL;
  std::vector<int> length(components, 2 * nj_q * static_cast<int>(s.nm));
  std::vector<MPI_Aint> at(components);
  for (int c = 0; c < components; ++c)
    at[c] = static_cast<MPI_Aint>((line_offset[c] + levels.begin * s.nm) * sizeof(Complex));
  MPI_Datatype t = MPI_DATATYPE_NULL;
  mpi_check(MPI_Type_create_hindexed(components, length.data(), at.data(), MPI_DOUBLE, &t),
            "MPI_Type_create_hindexed (slab lines)");
  mpi_check(MPI_Type_commit(&t), "MPI_Type_commit");
  return t;
}

TypedExchange::TypedExchange(int ranks, const TypeOf& send, const TypeOf& receive)
    : send_count_(ranks, 0),
      receive_count_(ranks, 0),
      zero_(ranks, 0),
      send_type_(ranks, MPI_DOUBLE),
      receive_type_(ranks, MPI_DOUBLE) {
  for (int q = 0; q < ranks; ++q) {
    if (MPI_Datatype s = send(q); s != MPI_DATATYPE_NULL) {
      send_type_[q] = s;
      send_count_[q] = 1;
    }
    if (MPI_Datatype r = receive(q); r != MPI_DATATYPE_NULL) {
      receive_type_[q] = r;
      receive_count_[q] = 1;
    }
  }
}

TypedExchange::~TypedExchange() { release(); }

TypedExchange::TypedExchange(TypedExchange&& o) noexcept
    : send_count_(std::move(o.send_count_)),
      receive_count_(std::move(o.receive_count_)),
      zero_(std::move(o.zero_)),
      send_type_(std::move(o.send_type_)),
      receive_type_(std::move(o.receive_type_)) {
  o.send_count_.clear();
  o.receive_count_.clear();
}

TypedExchange& TypedExchange::operator=(TypedExchange&& o) noexcept {
  if (this != &o) {
    release();
    send_count_ = std::move(o.send_count_);
    receive_count_ = std::move(o.receive_count_);
    zero_ = std::move(o.zero_);
    send_type_ = std::move(o.send_type_);
    receive_type_ = std::move(o.receive_type_);
    o.send_count_.clear();
    o.receive_count_.clear();
  }
  return *this;
}

void TypedExchange::release() {
  if (!mpi_active()) return;  // (after MPI_Finalize nothing may be freed; the process is ending)
  for (std::size_t q = 0; q < send_count_.size(); ++q)
    if (send_count_[q] != 0) MPI_Type_free(&send_type_[q]);
  for (std::size_t q = 0; q < receive_count_.size(); ++q)
    if (receive_count_[q] != 0) MPI_Type_free(&receive_type_[q]);
  send_count_.clear();
  receive_count_.clear();
}

void TypedExchange::run(const void* send, void* receive, MPI_Comm comm, const char* what) const {
  mpi_check(MPI_Alltoallw(send, send_count_.data(), zero_.data(), send_type_.data(), receive, receive_count_.data(),
                          zero_.data(), receive_type_.data(), comm),
            what);
}

}  // namespace capsflow::fluid
