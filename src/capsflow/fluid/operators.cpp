#include "capsflow/fluid/operators.hpp"

#include <algorithm>
#include <cmath>

namespace capsflow::fluid {
namespace {

// Periodic neighbours.
inline int up(int i, int n) { return i + 1 == n ? 0 : i + 1; }
inline int dn(int i, int n) { return i == 0 ? n - 1 : i - 1; }

// Threads only pay off on large grids (and hurt on small ones when cores are shared).
inline bool worth_threads(const Grid& g) { return g.plane() * static_cast<std::size_t>(g.ny) >= 32768; }

}  // namespace

void divergence(const Grid& g, const StaggeredVector& u, RealArray& div) {
  const double ihx = 1 / g.hx, ihy = 1 / g.hy, ihz = 1 / g.hz;
#pragma omp parallel for schedule(static) if (worth_threads(g))
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      for (int k = 0; k < g.nz; ++k) {
        const std::size_t c = g.index(j, i, k);
        div[c] = (u.x[g.index(j, up(i, g.nx), k)] - u.x[c]) * ihx + (u.y[g.index(j + 1, i, k)] - u.y[c]) * ihy +
                 (u.z[g.index(j, i, up(k, g.nz))] - u.z[c]) * ihz;
      }
}

double max_abs_divergence(const Grid& g, const StaggeredVector& u) {
  RealArray div(g.size(Location::centre));
  divergence(g, u, div);
  double m = 0;
  for (double d : div) m = std::max(m, std::abs(d));
  return m;
}

void gradient(const Grid& g, const RealArray& p, StaggeredVector& grad) {
  const double ihx = 1 / g.hx, ihy = 1 / g.hy, ihz = 1 / g.hz;
#pragma omp parallel for schedule(static) if (worth_threads(g))
  for (int j = 0; j <= g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      for (int k = 0; k < g.nz; ++k) {
        const std::size_t c = g.index(j, i, k);
        grad.y[c] = (j == 0 || j == g.ny) ? 0.0 : (p[c] - p[g.index(j - 1, i, k)]) * ihy;
        if (j == g.ny) continue;
        grad.x[c] = (p[c] - p[g.index(j, dn(i, g.nx), k)]) * ihx;
        grad.z[c] = (p[c] - p[g.index(j, i, dn(k, g.nz))]) * ihz;
      }
}

namespace {

// The undivided second differences along x, y and z of a field on the centre levels in y (x- or
// z-faces) at (j, i, k), with the wall values ub, ut through the ghosts 2 u_wall - f.
struct SecondDifferences {
  double x, y, z;
};
inline SecondDifferences centred_second_differences(const Grid& g, const double* f, int first, double ub, double ut,
                                                    int j, int i, int k) {
  auto at = [&g, first](int jj, int ii, int kk) { return g.index(jj - first, ii, kk); };  // f's row 0: level first
  const double fc = f[at(j, i, k)];
  const double fb = j > 0 ? f[at(j - 1, i, k)] : 2 * ub - fc;
  const double ft = j + 1 < g.ny ? f[at(j + 1, i, k)] : 2 * ut - fc;
  return {f[at(j, up(i, g.nx), k)] - 2 * fc + f[at(j, dn(i, g.nx), k)], ft - 2 * fc + fb,
          f[at(j, i, up(k, g.nz))] - 2 * fc + f[at(j, i, dn(k, g.nz))]};
}

// The same at an interior y-face (j in 1..Ny-1) of the v-component: its neighbours in y are
// stored, the wall levels included.
inline SecondDifferences face_second_differences(const Grid& g, const double* v, int first, int j, int i, int k) {
  auto at = [&g, first](int jj, int ii, int kk) { return g.index(jj - first, ii, kk); };
  const double fc = v[at(j, i, k)];
  return {v[at(j, up(i, g.nx), k)] - 2 * fc + v[at(j, dn(i, g.nx), k)], v[at(j + 1, i, k)] - 2 * fc + v[at(j - 1, i, k)],
          v[at(j, i, up(k, g.nz))] - 2 * fc + v[at(j, i, dn(k, g.nz))]};
}

// Lap of a field on the centre levels in y (x- or z-faces) with wall values ub, ut via ghosts.
void laplacian_centred(const Grid& g, const double* f, int first, double ub, double ut, double* lap, int out_first,
                       ItemRange cells) {
  const double ihx2 = 1 / (g.hx * g.hx), ihy2 = 1 / (g.hy * g.hy), ihz2 = 1 / (g.hz * g.hz);
#pragma omp parallel for schedule(static) if (worth_threads(g))
  for (int j = cells.begin; j < cells.end; ++j)
    for (int i = 0; i < g.nx; ++i)
      for (int k = 0; k < g.nz; ++k) {
        const SecondDifferences d = centred_second_differences(g, f, first, ub, ut, j, i, k);
        lap[g.index(j - out_first, i, k)] = d.x * ihx2 + d.y * ihy2 + d.z * ihz2;
      }
}

// One centre-level component (u or w) of sharpen().
void sharpen_centred(const Grid& g, const RealArray& f, double ub, double ut, double beta, RealArray& out) {
#pragma omp parallel for schedule(static) if (worth_threads(g))
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      for (int k = 0; k < g.nz; ++k) {
        const std::size_t c = g.index(j, i, k);
        const SecondDifferences d = centred_second_differences(g, f.data(), 0, ub, ut, j, i, k);
        out[c] = f[c] - beta * (d.x + d.y + d.z);
      }
}

}  // namespace

void laplacian(const Grid& g, const StaggeredVector& u, double u_wall_bottom, double u_wall_top,
               StaggeredVector& lap) {
  laplacian_levels(g, {u.x.data(), u.y.data(), u.z.data()}, 0, u_wall_bottom, u_wall_top,
                   {lap.x.data(), lap.y.data(), lap.z.data()}, 0, {0, g.ny}, {0, g.ny + 1});
}

void laplacian_levels(const Grid& g, const std::array<const double*, 3>& u, int first, double u_wall_bottom,
                      double u_wall_top, const std::array<double*, 3>& lap, int out_first, ItemRange cells,
                      ItemRange faces) {
  laplacian_centred(g, u[0], first, u_wall_bottom, u_wall_top, lap[0], out_first, cells);
  laplacian_centred(g, u[2], first, 0.0, 0.0, lap[2], out_first, cells);
  const double ihx2 = 1 / (g.hx * g.hx), ihy2 = 1 / (g.hy * g.hy), ihz2 = 1 / (g.hz * g.hz);
#pragma omp parallel for schedule(static) if (worth_threads(g))
  for (int j = faces.begin; j < faces.end; ++j)
    for (int i = 0; i < g.nx; ++i)
      for (int k = 0; k < g.nz; ++k) {
        const std::size_t c = g.index(j - out_first, i, k);
        if (j == 0 || j == g.ny) {
          lap[1][c] = 0.0;
          continue;
        }
        const SecondDifferences d = face_second_differences(g, u[1], first, j, i, k);
        lap[1][c] = d.x * ihx2 + d.y * ihy2 + d.z * ihz2;
      }
}

ItemRange sharpen_levels(const Grid& g, Location l, const RealArray& f, int first, int levels, double ub, double ut,
                         double beta, RealArray& out) {
  out.resize(f.size());
  const int all = g.levels(l);
  // A level needs its neighbours in y, unless a wall stands in for them.
  const int begin = first == 0 ? 0 : first + 1, end = first + levels == all ? all : first + levels - 1;
  const std::size_t plane = g.plane();
  auto at = [&](int j, int i, int k) { return static_cast<std::size_t>(j - first) * plane + static_cast<std::size_t>(i) * g.nz + k; };
  for (int j = begin; j < end; ++j)
    for (int i = 0; i < g.nx; ++i)
      for (int k = 0; k < g.nz; ++k) {
        const std::size_t c = at(j, i, k);
        const double fc = f[c];
        if (l == Location::y_face) {
          if (j == 0 || j == g.ny) {
            out[c] = fc;
            continue;
          }
          // face_second_differences, on these rows
          const double dx = f[at(j, up(i, g.nx), k)] - 2 * fc + f[at(j, dn(i, g.nx), k)];
          const double dy = f[at(j + 1, i, k)] - 2 * fc + f[at(j - 1, i, k)];
          const double dz = f[at(j, i, up(k, g.nz))] - 2 * fc + f[at(j, i, dn(k, g.nz))];
          out[c] = fc - beta * (dx + dy + dz);
          continue;
        }
        // centred_second_differences, on these rows
        const double fb = j > 0 ? f[at(j - 1, i, k)] : 2 * ub - fc;
        const double ft = j + 1 < g.ny ? f[at(j + 1, i, k)] : 2 * ut - fc;
        const double dx = f[at(j, up(i, g.nx), k)] - 2 * fc + f[at(j, dn(i, g.nx), k)];
        const double dy = ft - 2 * fc + fb;
        const double dz = f[at(j, i, up(k, g.nz))] - 2 * fc + f[at(j, i, dn(k, g.nz))];
        out[c] = fc - beta * (dx + dy + dz);
      }
  return {begin, std::max(begin, end)};
}

void sharpen(const Grid& g, const StaggeredVector& u, double u_wall_bottom, double u_wall_top, double beta,
             StaggeredVector& out) {
  sharpen_centred(g, u.x, u_wall_bottom, u_wall_top, beta, out.x);
  sharpen_centred(g, u.z, 0.0, 0.0, beta, out.z);
#pragma omp parallel for schedule(static) if (worth_threads(g))
  for (int j = 0; j <= g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      for (int k = 0; k < g.nz; ++k) {
        const std::size_t c = g.index(j, i, k);
        const double f = u.y[c];
        if (j == 0 || j == g.ny) {
          out.y[c] = f;
          continue;
        }
        const SecondDifferences d = face_second_differences(g, u.y.data(), 0, j, i, k);
        out.y[c] = f - beta * (d.x + d.y + d.z);
      }
}

void advection(const Grid& g, const StaggeredVector& vel, StaggeredVector& adv) {
  const RealArray &U = vel.x, &V = vel.y, &W = vel.z;
  const int nx = g.nx, ny = g.ny, nz = g.nz;
  const double ihx = 1 / g.hx, ihy = 1 / g.hy, ihz = 1 / g.hz;
  auto id = [&](int j, int i, int k) { return g.index(j, i, k); };
  // u v on the xy-edge (x-face i, y-face jj); zero on the walls where v = 0.
  auto fxy = [&](int jj, int i, int k) {
    if (jj == 0 || jj == ny) return 0.0;
    return 0.25 * (U[id(jj - 1, i, k)] + U[id(jj, i, k)]) * (V[id(jj, dn(i, nx), k)] + V[id(jj, i, k)]);
  };
  // u w on the xz-edge (x-face i, z-face kk) at centre level j.
  auto fxz = [&](int j, int i, int kk) {
    return 0.25 * (U[id(j, i, dn(kk, nz))] + U[id(j, i, kk)]) * (W[id(j, dn(i, nx), kk)] + W[id(j, i, kk)]);
  };
  // v w on the yz-edge (y-face jj, z-face kk); zero on the walls.
  auto fyz = [&](int jj, int i, int kk) {
    if (jj == 0 || jj == ny) return 0.0;
    return 0.25 * (V[id(jj, i, dn(kk, nz))] + V[id(jj, i, kk)]) * (W[id(jj - 1, i, kk)] + W[id(jj, i, kk)]);
  };
  auto sq = [](double a) { return a * a; };
#pragma omp parallel for schedule(static) if (worth_threads(g))
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i < nx; ++i)
      for (int k = 0; k < nz; ++k) {
        const std::size_t c = id(j, i, k);
        const int ip = up(i, nx), im = dn(i, nx), kp = up(k, nz), km = dn(k, nz);
        if (j < ny) {
          const double uc = U[c];
          adv.x[c] = (sq(0.5 * (uc + U[id(j, ip, k)])) - sq(0.5 * (U[id(j, im, k)] + uc))) * ihx +
                     (fxy(j + 1, i, k) - fxy(j, i, k)) * ihy + (fxz(j, i, kp) - fxz(j, i, k)) * ihz;
          const double wc = W[c];
          adv.z[c] = (fxz(j, ip, k) - fxz(j, i, k)) * ihx + (fyz(j + 1, i, k) - fyz(j, i, k)) * ihy +
                     (sq(0.5 * (wc + W[id(j, i, kp)])) - sq(0.5 * (W[id(j, i, km)] + wc))) * ihz;
        }
        if (j == 0 || j == ny) {
          adv.y[c] = 0.0;
          continue;
        }
        const double vc = V[c];
        adv.y[c] = (fxy(j, ip, k) - fxy(j, i, k)) * ihx +
                   (sq(0.5 * (vc + V[id(j + 1, i, k)])) - sq(0.5 * (V[id(j - 1, i, k)] + vc))) * ihy +
                   (fyz(j, i, kp) - fyz(j, i, k)) * ihz;
      }
}

}  // namespace capsflow::fluid
