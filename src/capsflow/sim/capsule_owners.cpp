#include "capsflow/sim/capsule_owners.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "capsflow/core/error.hpp"
#include "capsflow/core/mpi_session.hpp"
#include "capsflow/fluid/slab.hpp"
#include "capsflow/sim/marker_phase.hpp"

namespace capsflow::sim {

CapsuleOwners::CapsuleOwners(const fluid::Grid& grid, MPI_Comm comm)
    : comm_(comm), ranks_(mpi_size(comm)), rank_(mpi_rank(comm)), ny_(grid.ny), ly_(grid.ly), hy_(grid.hy) {
  level_block_ = fluid::Slab::of(grid, comm).level_block;
}

int CapsuleOwners::owner_of_height(double y) const {
  if (ranks_ <= 1) return 0;
  const double level = std::floor((y + 0.5 * ly_) / hy_);
  const int j = std::isfinite(level) ? static_cast<int>(std::clamp(level, 0.0, static_cast<double>(ny_ - 1))) : 0;
  return j / level_block_;  // fluid::Slab's blocks, in rank order
}

void CapsuleOwners::assign(const std::vector<Capsule>& capsules) {
  if (owner_.size() != capsules.size() && ranks_ <= 1) owner_.assign(capsules.size(), 0);  // (for owned())
  if (ranks_ <= 1) return;
  if (owner_.size() != capsules.size()) {  // first call: sized once (the step does not allocate)
    owner_.resize(capsules.size());
    std::size_t markers = 0;
    for (const auto& c : capsules) markers += c.x.size();
    buffer_.reserve(3 * markers + 4 * capsules.size());
  }
  for (std::size_t c = 0; c < capsules.size(); ++c) owner_[c] = owner_of_height(mean_point(capsules[c].x).y);
}

int CapsuleOwners::owned() const {
  if (ranks_ <= 1) return static_cast<int>(owner_.size());  // every capsule
  return static_cast<int>(std::count(owner_.begin(), owner_.end(), rank_));
}

void CapsuleOwners::reduce(std::vector<double>& buffer) const {
  if (buffer.empty()) return;
  mpi_check(MPI_Allreduce(MPI_IN_PLACE, buffer.data(), static_cast<int>(buffer.size()), MPI_DOUBLE, MPI_SUM, comm_),
            "MPI_Allreduce (capsules' owners' values)");
}

double CapsuleOwners::min(double value) const {
  if (!distributed()) return value;
  mpi_check(MPI_Allreduce(MPI_IN_PLACE, &value, 1, MPI_DOUBLE, MPI_MIN, comm_), "MPI_Allreduce (smallest value)");
  return value;
}

long CapsuleOwners::sum(long count) const {
  if (!distributed()) return count;
  mpi_check(MPI_Allreduce(MPI_IN_PLACE, &count, 1, MPI_LONG, MPI_SUM, comm_), "MPI_Allreduce (count)");
  return count;
}

void CapsuleOwners::combine_flags(std::vector<char>& flags) const {
  if (!distributed() || flags.empty()) return;
  mpi_check(MPI_Allreduce(MPI_IN_PLACE, flags.data(), static_cast<int>(flags.size()), MPI_BYTE, MPI_BOR, comm_),
            "MPI_Allreduce (capsule flags)");
}

void CapsuleOwners::throw_first(std::vector<std::exception_ptr>& errors) const {
  const int n = static_cast<int>(errors.size());
  if (!distributed()) {
    for (auto& e : errors)
      if (e) {
        std::exception_ptr first = e;
        for (auto& other : errors) other = nullptr;  // later capsules' errors must not come back next step
        std::rethrow_exception(first);
      }
    return;
  }
  int first = n;
  for (int c = 0; c < n; ++c)
    if (errors[c] && mine(c)) {
      first = c;
      break;
    }
  mpi_check(MPI_Allreduce(MPI_IN_PLACE, &first, 1, MPI_INT, MPI_MIN, comm_), "MPI_Allreduce (first capsule error)");
  if (first == n) return;
  // The owner sends its error's category and message; every rank throws.
  std::exception_ptr mine_error = mine(first) ? std::exchange(errors[first], nullptr) : nullptr;
  std::string message;
  int category = -1;  // -1: not a capsflow Error
  if (mine_error) {
    try {
      std::rethrow_exception(mine_error);
    } catch (const Error& e) {
      message = e.what();
      category = static_cast<int>(e.category());
    } catch (const std::exception& e) {
      message = e.what();
    } catch (...) {
      message = "an unknown error";
    }
  }
  const int root = owner(static_cast<std::size_t>(first));
  int length = static_cast<int>(message.size());
  mpi_check(MPI_Bcast(&category, 1, MPI_INT, root, comm_), "MPI_Bcast (capsule error)");
  mpi_check(MPI_Bcast(&length, 1, MPI_INT, root, comm_), "MPI_Bcast (capsule error)");
  message.resize(static_cast<std::size_t>(length));
  mpi_check(MPI_Bcast(message.data(), length, MPI_CHAR, root, comm_), "MPI_Bcast (capsule error)");
  for (auto& e : errors) e = nullptr;  // what later capsules caught is not reported (as in one process)
  if (mine_error) std::rethrow_exception(mine_error);
  if (category == static_cast<int>(ErrorCategory::numerical)) throw NumericalError(message);
  if (category >= 0) throw Error(static_cast<ErrorCategory>(category), message);
  throw std::runtime_error("on rank " + std::to_string(root) + ": " + message);
}

}  // namespace capsflow::sim
