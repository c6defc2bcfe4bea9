#include "capsflow/ib/transfer.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "capsflow/core/error.hpp"
#include "capsflow/core/thread_share.hpp"
#include "capsflow/ib/stencil.hpp"

namespace capsflow::ib {

namespace {

int wrap(int i, const Axis& a) {
  if (!a.periodic) return i;
  i %= a.n;
  return i < 0 ? i + a.n : i;
}

}  // namespace

Stencil1D stencil_1d(const Axis& a, Kernel kernel, double x, bool& inside) {
  const double hw = support_half_width(kernel);
  const double s = (x - a.origin) / a.h;  // position in node units
  Stencil1D st;
  st.first = static_cast<int>(std::floor(s - hw)) + 1;
  const int last = static_cast<int>(std::ceil(s + hw)) - 1;
  st.count = last - st.first + 1;
  inside = a.periodic || (st.first >= 0 && last <= a.n - 1);
  if (!inside || st.count > max_stencil_width + 1 || st.count < 0) {  // (a NaN position lands here too)
    inside = false;
    st.count = 0;
    return st;
  }
  for (int m = 0; m < st.count; ++m) {
    st.w[m] = kernel_value(kernel, s - (st.first + m));
    st.node[m] = wrap(st.first + m, a);
  }
  return st;
}

Stencil1D stencil_1d(const Axis& a, Kernel kernel, double x, int p, int axis, const std::string& what) {
  bool inside = true;
  Stencil1D st = stencil_1d(a, kernel, x, inside);
  if (!inside)
    throw NumericalError(fmt::format(
        "{} {} at {} = {:.6g} is within the kernel half-width ({} grid spacings) of a wall: the immersed boundary "
        "would reach through it (refine the grid, or keep capsules further from the walls)",
        what, p, "xyz"[axis], x, support_half_width(kernel)));
  return st;
}

namespace {

struct Stencil3D {
  Stencil1D x, y, z;
};

Stencil3D stencil_3d(const Lattice& L, Kernel kernel, const Vec3& X, int p, const std::string& what) {
  return {stencil_1d(L.x, kernel, X.x, p, 0, what), stencil_1d(L.y, kernel, X.y, p, 1, what),
          stencil_1d(L.z, kernel, X.z, p, 2, what)};
}

}  // namespace

void spread(const Lattice& L, Kernel kernel, const std::vector<Vec3>& points, const std::vector<double>& values,
            double* field, const std::string& what) {
  const double inv_volume = 1.0 / L.cell_volume();
  const int np = static_cast<int>(points.size());
  // Validate (and throw) outside the parallel region. The buffer grows to the
  // largest marker count once and is reused, so a time step allocates nothing.
  // (thread_local for callers on several threads; the parallel region below
  // reads the calling thread's buffer through this reference.)
  static thread_local std::vector<Stencil3D> buffer;
  buffer.resize(static_cast<std::size_t>(np));
  std::vector<Stencil3D>& st = buffer;
  for (int p = 0; p < np; ++p) st[p] = stencil_3d(L, kernel, points[p], p, what);
#pragma omp parallel
  {
    // This thread's y-levels: a contiguous block, so each grid value is owned by one thread.
    const auto [j0, j1] = thread_share(L.y.n, omp_get_thread_num(), omp_get_num_threads());
    for (int p = 0; p < np; ++p) {
      const Stencil3D& s = st[p];
      const double f = values[p] * inv_volume;
      for (int b = 0; b < s.y.count; ++b) {
        const int j = s.y.node[b];
        if (j < j0 || j >= j1) continue;
        for (int a = 0; a < s.x.count; ++a) {
          const int i = s.x.node[a];
          const double fy = f * s.y.w[b] * s.x.w[a];
          double* row = field + L.index(j, i, 0);
          for (int c = 0; c < s.z.count; ++c) row[s.z.node[c]] += fy * s.z.w[c];
        }
      }
    }
  }
}

void interpolate(const Lattice& L, Kernel kernel, const double* field, const std::vector<Vec3>& points,
                 std::vector<double>& out, const std::string& what) {
  const int np = static_cast<int>(points.size());
  out.resize(static_cast<std::size_t>(np));
  // The stencils once, validated outside the parallel region (throws), as in spread.
  static thread_local std::vector<Stencil3D> buffer;
  buffer.resize(static_cast<std::size_t>(np));
  std::vector<Stencil3D>& st = buffer;
  for (int p = 0; p < np; ++p) st[p] = stencil_3d(L, kernel, points[p], p, what);
#pragma omp parallel for schedule(static)
  for (int p = 0; p < np; ++p) {
    const Stencil3D& s = st[p];
    double sum = 0;
    for (int b = 0; b < s.y.count; ++b) {
      const int j = s.y.node[b];
      for (int a = 0; a < s.x.count; ++a) {
        const int i = s.x.node[a];
        const double* row = field + L.index(j, i, 0);
        double zsum = 0;
        for (int c = 0; c < s.z.count; ++c) zsum += row[s.z.node[c]] * s.z.w[c];
        sum += s.y.w[b] * s.x.w[a] * zsum;
      }
    }
    out[p] = sum;
  }
}

}  // namespace capsflow::ib
