#include "capsflow/ib/marker_transfer.hpp"

#include <omp.h>

#include <algorithm>
#include <bit>
#include <string>

#include "capsflow/core/error.hpp"
#include "capsflow/core/thread_share.hpp"
#include "capsflow/ib/transfer.hpp"

namespace capsflow::ib {

namespace {

bool same_axis(const Axis& a, const Axis& b) {
  return a.n == b.n && a.origin == b.origin && a.h == b.h && a.periodic == b.periodic;
}

const Axis& axis_of(const Lattice& L, int k) { return k == 0 ? L.x : (k == 1 ? L.y : L.z); }

// This thread's block of n items (contiguous, so each level or marker is owned by one thread).
ItemRange share_of_this_thread(int n) { return thread_share(n, omp_get_thread_num(), omp_get_num_threads()); }

// Calls f(c, i, m) for this thread's static block of the markers m of all capsules (capsule c's
// markers are [offset[c], offset[c+1]), i = m - offset[c]), in order; call inside a parallel region.
template <class F>
void for_markers_of_thread(const std::vector<std::size_t>& offset, F f) {
  const std::size_t ncap = offset.size() - 1;
  const ItemRange own = share_of_this_thread(static_cast<int>(offset.back()));
  const std::size_t m0 = static_cast<std::size_t>(own.begin), m1 = static_cast<std::size_t>(own.end);
  std::size_t c = static_cast<std::size_t>(std::upper_bound(offset.begin(), offset.end(), m0) - offset.begin()) - 1;
  for (std::size_t m = m0; m < m1; ++m) {
    while (c + 1 < ncap && m >= offset[c + 1]) ++c;
    f(c, m - offset[c], m);
  }
}

}  // namespace

MarkerTransfer::MarkerTransfer(const std::array<Lattice, 3>& lattices, Kernel kernel) : lattices_(lattices), kernel_(kernel) {
  for (int d = 0; d < 3; ++d) whole_[d] = {0, lattices_[d].y.n};
  spread_window_ = whole_;
  for (int k = 0; k < 3; ++k) {
    AxisUse& u = axes_[k];
    for (int d = 0; d < 3; ++d) {
      const Axis& a = axis_of(lattices_[d], k);
      int found = -1;
      for (int m = 0; m < u.count; ++m)
        if (same_axis(u.distinct[m], a)) found = m;
      if (found < 0) {
        found = u.count++;
        u.distinct[found] = a;
      }
      u.of_lattice[d] = found;
    }
  }
}

void MarkerTransfer::size_for(const std::vector<const std::vector<Vec3>*>& sets) {
  offset_.resize(sets.size() + 1);
  offset_[0] = 0;
  for (std::size_t c = 0; c < sets.size(); ++c) offset_[c + 1] = offset_[c] + sets[c]->size();
  const std::size_t n = offset_.back();
  stencils_.resize(n * 6);  // grows once to the largest marker count, then reused
  outside_.resize(n);
}

// This thread's static block of the markers of all capsules (a single capsule's markers shared
// between the threads too); each marker's stencils depend on it alone. Returns whether one of them
// reaches through a wall.
bool MarkerTransfer::locate_share(const std::vector<const std::vector<Vec3>*>& sets) {
  bool any_outside = false;
  for_markers_of_thread(offset_, [&](std::size_t c, std::size_t i, std::size_t m) {
    const Vec3& X = (*sets[c])[i];
    const bool far = X.y < locate_lo_ || X.y >= locate_hi_;  // (a NaN is not far: it fails below)
    bool out = false;
    for (int k = 0; k < 3; ++k)
      for (int u = 0; u < axes_[k].count; ++u) {
        if (far && k != 1) {
          stencils_[(m * 3 + k) * 2 + u].count = 0;  // no x or z support: it adds to no point, reads none
          continue;
        }
        bool inside = true;
        stencils_[(m * 3 + k) * 2 + u] = stencil_1d(axes_[k].distinct[u], kernel_, X[k], inside);
        out = out || !inside;
      }
    outside_[m] = out ? 1 : 0;
    any_outside = any_outside || out;
  });
  return any_outside;
}

// The error ib::spread would give: the first capsule with such a marker, component by component,
// point by point.
void MarkerTransfer::throw_for_outside(const std::vector<const std::vector<Vec3>*>& sets,
                                       const std::vector<std::string>& names) const {
  for (std::size_t c = 0; c < sets.size(); ++c) {
    if (std::none_of(outside_.begin() + offset_[c], outside_.begin() + offset_[c + 1], [](char o) { return o != 0; })) continue;
    const std::vector<Vec3>& x = *sets[c];
    for (int d = 0; d < 3; ++d)
      for (std::size_t i = 0; i < x.size(); ++i)
        for (int k = 0; k < 3; ++k)
          stencil_1d(axis_of(lattices_[d], k), kernel_, x[i][k], static_cast<int>(i), k, names.at(c));  // throws
  }
}

void MarkerTransfer::locate(const std::vector<const std::vector<Vec3>*>& sets, const std::vector<std::string>& names) {
  size_for(sets);
  bool any_outside = false;
#pragma omp parallel reduction(|| : any_outside)
  any_outside = locate_share(sets);
  if (any_outside) throw_for_outside(sets, names);
}

// Each thread owns whole y-levels of each field (of the rows its window holds that lie in the
// lattice): it sets them (when asked) and adds every marker's contribution that falls on them, in
// (capsule, marker) order.
void MarkerTransfer::spread_share(const std::vector<const std::vector<Vec3>*>& forces, const std::array<double*, 3>& fields,
                                  const std::array<double, 3>* set_to, SpreadRecord* record,
                                  const std::array<bool, 3>& rows_only) const {
  const int ncap = static_cast<int>(forces.size());
  for (int d = 0; d < 3; ++d) {
    const Lattice& L = lattices_[d];
    const LevelWindow& w = spread_window_[d];
    const double inv_volume = 1.0 / L.cell_volume();
    const int lo = std::max(w.first, 0), hi = std::min(w.first + w.count, L.y.n);
    const ItemRange own = share_of_this_thread(std::max(0, hi - lo));
    const int j0 = lo + own.begin, j1 = lo + own.end;
    double* field = fields[d];  // row r is lattice level w.first + r
    // Rows (level, x) of this thread's levels that the markers reach, when a record keeps them.
    unsigned char* touched = record != nullptr ? record->touched_[d].data() : nullptr;
    if (set_to != nullptr && j0 < j1) {
      const long rows_begin = static_cast<long>(j0 - w.first) * L.x.n, rows_end = static_cast<long>(j1 - w.first) * L.x.n;
      if (rows_only[d]) {
        for (long r = rows_begin; r < rows_end; ++r)
          if (touched[r] != 0) {
            std::fill(field + r * L.z.n, field + (r + 1) * L.z.n, (*set_to)[d]);
            touched[r] = 0;
          }
      } else {
        std::fill(field + rows_begin * L.z.n, field + rows_end * L.z.n, (*set_to)[d]);
        if (touched != nullptr) std::fill(touched + rows_begin, touched + rows_end, 0);
      }
    }
    for (int c = 0; c < ncap; ++c) {
      const std::vector<Vec3>& F = *forces[c];
      for (std::size_t i = 0; i < F.size(); ++i) {
        const std::size_t m = offset_[c] + i;
        const Stencil1D& sy = weights(m, d, 1);
        const Stencil1D& sx = weights(m, d, 0);
        const Stencil1D& sz = weights(m, d, 2);
        const double f = F[i][d] * inv_volume;
        for (int b = 0; b < sy.count; ++b) {
          const int j = sy.node[b];
          if (j < j0 || j >= j1) continue;
          for (int a = 0; a < sx.count; ++a) {
            const int ii = sx.node[a];
            const double fy = f * sy.w[b] * sx.w[a];
            double* row = field + L.index(j - w.first, ii, 0);
            for (int k = 0; k < sz.count; ++k) row[sz.node[k]] += fy * sz.w[k];
            if (touched != nullptr) touched[static_cast<long>(j - w.first) * L.x.n + ii] = 1;
          }
        }
      }
    }
  }
}

void MarkerTransfer::spread(const std::vector<const std::vector<Vec3>*>& forces, const std::array<double*, 3>& fields,
                            const std::array<double, 3>* set_to) const {
#pragma omp parallel
  spread_share(forces, fields, set_to);
}

// Which fields hold what the record says (then only its rows are set back), and the record made
// ready for this spread: its row flags sized to the windows (once), its description invalid until
// the spread has completed.
std::array<bool, 3> MarkerTransfer::prepare(SpreadRecord& record, const std::array<double*, 3>& fields,
                                            const std::array<double, 3>& set_to) const {
  std::array<bool, 3> rows_only{};
  for (int d = 0; d < 3; ++d) {
    const LevelWindow& w = spread_window_[d];
    const std::size_t rows = static_cast<std::size_t>(std::max(0, w.count)) * static_cast<std::size_t>(lattices_[d].x.n);
    rows_only[d] = record.valid_ && record.fields_[d] == fields[d] && record.window_[d].first == w.first &&
                   record.window_[d].count == w.count && record.value_bits_[d] == std::bit_cast<std::uint64_t>(set_to[d]) &&
                   record.touched_[d].size() == rows;
    if (record.touched_[d].size() != rows) record.touched_[d].assign(rows, 0);  // first use, or a new window
    record.fields_[d] = fields[d];
    record.window_[d] = w;
    record.value_bits_[d] = std::bit_cast<std::uint64_t>(set_to[d]);
  }
  record.valid_ = false;
  return rows_only;
}

// One region: the weights, a barrier (a level's sum needs every marker's weights), the spread. A
// marker reaching through a wall stops the spread before it writes outside a field; the error is
// thrown after the region (an exception may not leave it).
void MarkerTransfer::locate_and_spread(const std::vector<const std::vector<Vec3>*>& sets, const std::vector<std::string>& names,
                                       const std::vector<const std::vector<Vec3>*>& forces,
                                       const std::array<double*, 3>& fields, const std::array<double, 3>& set_to,
                                       SpreadRecord* record) {
  size_for(sets);
  const std::array<bool, 3> rows_only = record != nullptr ? prepare(*record, fields, set_to) : std::array<bool, 3>{};
  bool any_outside = false;
#pragma omp parallel
  {
    if (locate_share(sets)) {
#pragma omp atomic write
      any_outside = true;
    }
#pragma omp barrier
    bool stop;
#pragma omp atomic read
    stop = any_outside;
    if (!stop) spread_share(forces, fields, &set_to, record, rows_only);
  }
  if (any_outside) throw_for_outside(sets, names);  // the record stays invalid: the fields were not set
  if (record != nullptr) record->valid_ = true;
}

void MarkerTransfer::interpolate(const std::array<const double*, 3>& fields, const std::vector<std::vector<Vec3>*>& out) const {
  bool reached_out = false;
#pragma omp parallel reduction(|| : reached_out)
  reached_out = interpolate_markers(fields, whole_, nullptr, out);
  (void)reached_out;  // the whole lattice holds every support (locate checked the walls)
}

void MarkerTransfer::interpolate(const std::array<const double*, 3>& fields, const std::array<LevelWindow, 3>& windows,
                                 const std::vector<char>& mine, const std::vector<std::vector<Vec3>*>& out) const {
  bool reached_out = false;
#pragma omp parallel reduction(|| : reached_out)
  reached_out = interpolate_markers(fields, windows, &mine, out);
  if (!reached_out) return;
  for (std::size_t m = 0; m < markers(); ++m) {
    if (mine[m] == 0) continue;
    for (int d = 0; d < 3; ++d) {
      const LevelWindow s = y_support(m, d), w = windows[d];
      if (s.first < w.first || s.first + s.count > w.first + w.count)
        throw NumericalError("marker " + std::to_string(m) + ": its kernel reaches y-levels " + std::to_string(s.first) +
                             ".." + std::to_string(s.first + s.count - 1) + " of lattice " + std::to_string(d) +
                             ", outside the levels " + std::to_string(w.first) + ".." +
                             std::to_string(w.first + w.count - 1) + " this rank holds (a halo too thin)");
    }
  }
}

// This thread's block of the markers (those of `mine`, when given); returns whether one of them
// reaches outside the windows (it is then not interpolated).
bool MarkerTransfer::interpolate_markers(const std::array<const double*, 3>& fields, const std::array<LevelWindow, 3>& windows,
                                         const std::vector<char>* mine, const std::vector<std::vector<Vec3>*>& out) const {
  bool reached_out = false;
  for_markers_of_thread(offset_, [&](std::size_t c, std::size_t i, std::size_t m) {
    if (mine != nullptr && (*mine)[m] == 0) return;
    for (int d = 0; d < 3; ++d) {
      const Stencil1D& sy = weights(m, d, 1);
      const LevelWindow& w = windows[d];
      if (sy.count > 0 && (sy.node[0] < w.first || sy.node[sy.count - 1] >= w.first + w.count)) {
        reached_out = true;
        return;
      }
    }
    Vec3& U = (*out[c])[i];
    for (int d = 0; d < 3; ++d) {
      const Lattice& L = lattices_[d];
      const Stencil1D& sy = weights(m, d, 1);
      const Stencil1D& sx = weights(m, d, 0);
      const Stencil1D& sz = weights(m, d, 2);
      const double* field = fields[d];  // row r is lattice level windows[d].first + r
      double sum = 0;
      for (int b = 0; b < sy.count; ++b) {
        const int j = sy.node[b] - windows[d].first;
        for (int a = 0; a < sx.count; ++a) {
          const double* row = field + L.index(j, sx.node[a], 0);
          double zsum = 0;
          for (int k = 0; k < sz.count; ++k) zsum += row[sz.node[k]] * sz.w[k];
          sum += sy.w[b] * sx.w[a] * zsum;
        }
      }
      U[d] = sum;
    }
  });
  return reached_out;
}

}  // namespace capsflow::ib
