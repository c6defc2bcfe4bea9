#include "capsflow/fluid/viscosity.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "capsflow/core/error.hpp"
#include "capsflow/fluid/operators.hpp"

namespace capsflow::fluid {
namespace {

inline int up(int i, int n) { return i + 1 == n ? 0 : i + 1; }
inline int dn(int i, int n) { return i == 0 ? n - 1 : i - 1; }
inline bool worth_threads(const Grid& g) { return g.plane() * static_cast<std::size_t>(g.ny) >= 32768; }

}  // namespace

ViscosityField::ViscosityField(const Grid& g)
    : centre(g.size(Location::centre), 1.0),
      xy(g.size(Location::y_face), 1.0),
      xz(g.size(Location::centre), 1.0),
      yz(g.size(Location::y_face), 1.0) {}

ViscosityField ViscosityField::from_indicator(const Grid& g, const RealArray& ind, double lambda) {
  if (!(lambda > 0)) throw ConfigError("viscosity ratio must be positive, got " + std::to_string(lambda));
  ViscosityField m(g);
  for (std::size_t q = 0; q < m.centre.size(); ++q) m.centre[q] = 1.0 + (lambda - 1.0) * ind[q];
  const RealArray& c = m.centre;
  for (int j = 0; j <= g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      for (int k = 0; k < g.nz; ++k) {
        const std::size_t q = g.index(j, i, k);
        // xy-edge (x-face i, y-face j): centres (i-1, i) x (j-1, j), only those inside the walls.
        // yz-edge (y-face j, z-face k): centres (j-1, j) x (k-1, k).
        double sxy = 0, syz = 0;
        int n = 0;
        for (int jj : {j - 1, j}) {
          if (jj < 0 || jj >= g.ny) continue;
          sxy += c[g.index(jj, i, k)] + c[g.index(jj, dn(i, g.nx), k)];
          syz += c[g.index(jj, i, k)] + c[g.index(jj, i, dn(k, g.nz))];
          n += 2;
        }
        m.xy[q] = sxy / n;
        m.yz[q] = syz / n;
        if (j < g.ny)  // xz-edge (x-face i, z-face k) at centre level j
          m.xz[q] = 0.25 * (c[q] + c[g.index(j, dn(i, g.nx), k)] + c[g.index(j, i, dn(k, g.nz))] +
                            c[g.index(j, dn(i, g.nx), dn(k, g.nz))]);
      }
  return m;
}

ViscosityField ViscosityField::from_function(const Grid& g, const std::function<double(double, double, double)>& mu) {
  ViscosityField m(g);
  for (int j = 0; j <= g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      for (int k = 0; k < g.nz; ++k) {
        const std::size_t q = g.index(j, i, k);
        const double xc = g.x(Location::centre, i), xf = g.x(Location::x_face, i);
        const double yc = g.y(Location::centre, j), yf = g.y(Location::y_face, j);
        const double zc = g.z(Location::centre, k), zf = g.z(Location::z_face, k);
        m.xy[q] = mu(xf, yf, zc);
        m.yz[q] = mu(xc, yf, zf);
        if (j < g.ny) {
          m.centre[q] = mu(xc, yc, zc);
          m.xz[q] = mu(xf, yc, zf);
        }
      }
  return m;
}

double ViscosityField::min() const {
  double m = centre.empty() ? 1.0 : centre[0];
  for (const RealArray* a : {&centre, &xy, &xz, &yz})
    for (double v : *a) m = std::min(m, v);
  return m;
}

double ViscosityField::max() const {
  double m = centre.empty() ? 1.0 : centre[0];
  for (const RealArray* a : {&centre, &xy, &xz, &yz})
    for (double v : *a) m = std::max(m, v);
  return m;
}

double preconditioner_viscosity(double mu_min, double mu_max) { return std::sqrt(mu_min * mu_max); }

void viscous_stress_divergence(const Grid& g, const ViscosityField& mu, const StaggeredVector& vel, double ub,
                               double ut, StaggeredVector& out) {
  const RealArray &U = vel.x, &V = vel.y, &W = vel.z;
  const int nx = g.nx, ny = g.ny, nz = g.nz;
  const double ihx = 1 / g.hx, ihy = 1 / g.hy, ihz = 1 / g.hz;
  auto id = [&](int j, int i, int k) { return g.index(j, i, k); };
  // Normal stresses at centres: 2 mu du/dx, 2 mu dv/dy, 2 mu dw/dz.
  auto txx = [&](int j, int i, int k) { return 2 * mu.centre[id(j, i, k)] * (U[id(j, up(i, nx), k)] - U[id(j, i, k)]) * ihx; };
  auto tyy = [&](int j, int i, int k) { return 2 * mu.centre[id(j, i, k)] * (V[id(j + 1, i, k)] - V[id(j, i, k)]) * ihy; };
  auto tzz = [&](int j, int i, int k) { return 2 * mu.centre[id(j, i, k)] * (W[id(j, i, up(k, nz))] - W[id(j, i, k)]) * ihz; };
  // du/dy, dw/dy on y-face jj, with the wall ghost u_{-1} = 2 u_wall - u_0 (so 2 (u_0 - u_wall)/hy).
  auto dy_centred = [&](const RealArray& F, int jj, int i, int k, double fb, double ft) {
    if (jj == 0) return 2 * (F[id(0, i, k)] - fb) * ihy;
    if (jj == ny) return 2 * (ft - F[id(ny - 1, i, k)]) * ihy;
    return (F[id(jj, i, k)] - F[id(jj - 1, i, k)]) * ihy;
  };
  // Shear stresses on the edges.
  auto txy = [&](int jj, int i, int k) {  // x-face i, y-face jj
    return mu.xy[id(jj, i, k)] * (dy_centred(U, jj, i, k, ub, ut) + (V[id(jj, i, k)] - V[id(jj, dn(i, nx), k)]) * ihx);
  };
  auto txz = [&](int j, int i, int kk) {  // x-face i, z-face kk
    return mu.xz[id(j, i, kk)] * ((U[id(j, i, kk)] - U[id(j, i, dn(kk, nz))]) * ihz +
                                  (W[id(j, i, kk)] - W[id(j, dn(i, nx), kk)]) * ihx);
  };
  auto tyz = [&](int jj, int i, int kk) {  // y-face jj, z-face kk
    return mu.yz[id(jj, i, kk)] * ((V[id(jj, i, kk)] - V[id(jj, i, dn(kk, nz))]) * ihz + dy_centred(W, jj, i, kk, 0.0, 0.0));
  };
#pragma omp parallel for schedule(static) if (worth_threads(g))
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i < nx; ++i)
      for (int k = 0; k < nz; ++k) {
        const std::size_t c = id(j, i, k);
        if (j < ny) {
          out.x[c] = (txx(j, i, k) - txx(j, dn(i, nx), k)) * ihx + (txy(j + 1, i, k) - txy(j, i, k)) * ihy +
                     (txz(j, i, up(k, nz)) - txz(j, i, k)) * ihz;
          out.z[c] = (txz(j, up(i, nx), k) - txz(j, i, k)) * ihx + (tyz(j + 1, i, k) - tyz(j, i, k)) * ihy +
                     (tzz(j, i, k) - tzz(j, i, dn(k, nz))) * ihz;
        }
        if (j == 0 || j == ny) {
          out.y[c] = 0.0;
          continue;
        }
        out.y[c] = (txy(j, up(i, nx), k) - txy(j, i, k)) * ihx + (tyy(j, i, k) - tyy(j - 1, i, k)) * ihy +
                   (tyz(j, i, up(k, nz)) - tyz(j, i, k)) * ihz;
      }
}

VariableViscositySolver::VariableViscositySolver(const Grid& grid, double alpha, double beta, double mu0,
                                                 KrylovOptions options, int threads, Planning planning)
    : grid_(grid),
      alpha_(alpha),
      beta_(beta),
      mu0_(mu0),
      opt_(options),
      threads_(std::max(1, threads)),
      s0_(grid, {alpha, beta * mu0}, threads, planning),
      x_(grid),
      k_(grid),
      lap_(grid),
      b0_(grid),
      p_(grid.size(Location::centre)),
      partials_(3 * grid.ny + 1) {
  if (!(mu0 > 0)) throw ConfigError("preconditioner viscosity mu0 must be positive");
  if (options.restart < 1 || options.max_iterations < 1 || !(options.tolerance > 0))
    throw ConfigError("Krylov options need restart >= 1, max_iterations >= 1, tolerance > 0");
  v_.reserve(options.restart + 1);
  for (int i = 0; i <= options.restart; ++i) v_.emplace_back(grid);
  const std::size_t m = options.restart;
  h_.assign((m + 1) * m, 0.0);
  cs_.assign(m, 0.0);
  sn_.assign(m, 0.0);
  g_.assign(m + 1, 0.0);
  y_.assign(m, 0.0);
}

double VariableViscositySolver::dot(const StaggeredVector& a, const StaggeredVector& b) const {
  // Per-level partial sums, added in a fixed order: bitwise independent of the thread count.
  const Grid& g = grid_;
  const int levels = 3 * g.ny + 1;
  std::vector<double>& part = partials_;
#pragma omp parallel for schedule(static) num_threads(threads_) if (worth_threads(g))
  for (int l = 0; l < levels; ++l) {
    const RealArray *pa, *pb;
    int j = l;
    if (l < g.ny) { pa = &a.x; pb = &b.x; }
    else if (l < 2 * g.ny + 1) { pa = &a.y; pb = &b.y; j = l - g.ny; }
    else { pa = &a.z; pb = &b.z; j = l - 2 * g.ny - 1; }
    const double *x = pa->data() + g.index(j, 0, 0), *y = pb->data() + g.index(j, 0, 0);
    double s = 0;
    for (std::size_t q = 0; q < g.plane(); ++q) s += x[q] * y[q];
    part[l] = s;
  }
  double s = 0;
  for (int l = 0; l < levels; ++l) s += part[l];
  return s;
}

void VariableViscositySolver::axpy(double a, const StaggeredVector& x, StaggeredVector& y) const {
  for (auto [px, py] : {std::pair{&x.x, &y.x}, {&x.y, &y.y}, {&x.z, &y.z}}) {
    const std::size_t n = px->size();
    const double* xs = px->data();
    double* ys = py->data();
#pragma omp parallel for simd schedule(static) num_threads(threads_) if (n >= 32768)
    for (std::size_t q = 0; q < n; ++q) ys[q] += a * xs[q];
  }
}

void VariableViscositySolver::scale(double a, StaggeredVector& x) const {
  for (RealArray* p : {&x.x, &x.y, &x.z}) {
    const std::size_t n = p->size();
    double* xs = p->data();
#pragma omp parallel for simd schedule(static) num_threads(threads_) if (n >= 32768)
    for (std::size_t q = 0; q < n; ++q) xs[q] *= a;
  }
}

void VariableViscositySolver::apply(const ViscosityField& mu, const StaggeredVector& x, StaggeredVector& y) {
  // K x = beta [V_mu(x) - mu0 Lap_h x] (homogeneous walls), then y = x - S0(K x).
  viscous_stress_divergence(grid_, mu, x, 0.0, 0.0, k_);
  laplacian(grid_, x, 0.0, 0.0, lap_);
  axpy(-mu0_, lap_, k_);
  scale(beta_, k_);
  s0_.solve_perturbation(k_, y, p_);
  scale(-1.0, y);
  axpy(1.0, x, y);
}

KrylovReport VariableViscositySolver::solve(const ViscosityField& mu, const StaggeredVector& f, FlowField& out) {
  const Grid& g = grid_;
  const int m = opt_.restart;
  // b0 = f + beta V_mu(U): the base shear is not a solution when mu varies.
  set_shear(g, out);
  viscous_stress_divergence(g, mu, out.u, g.wall_u_bottom(), g.wall_u_top(), b0_);
  scale(beta_, b0_);
  axpy(1.0, f, b0_);
  for (RealArray* a : {&x_.x, &x_.y, &x_.z}) std::fill(a->begin(), a->end(), 0.0);

  KrylovReport rep;
  double bnorm = 0;
  auto H = [&](int i, int j) -> double& { return h_[static_cast<std::size_t>(j) * (m + 1) + i]; };
  for (;;) {
    // Residual of (I - S0 K) x = S0 b0:  S0(b0 + K x) - x.
    if (rep.iterations == 0) {
      s0_.solve_perturbation(b0_, v_[0], p_);
    } else {
      viscous_stress_divergence(g, mu, x_, 0.0, 0.0, k_);
      laplacian(g, x_, 0.0, 0.0, lap_);
      axpy(-mu0_, lap_, k_);
      scale(beta_, k_);
      axpy(1.0, b0_, k_);
      s0_.solve_perturbation(k_, v_[0], p_);
      axpy(-1.0, x_, v_[0]);
    }
    const double rnorm = std::sqrt(dot(v_[0], v_[0]));
    if (rep.iterations == 0) bnorm = rnorm;
    rep.residual = bnorm > 0 ? rnorm / bnorm : 0.0;
    if (bnorm == 0 || rnorm <= opt_.tolerance * bnorm) break;
    if (rep.iterations >= opt_.max_iterations)
      throw NumericalError("variable-viscosity GMRES did not converge: relative residual " +
                           std::to_string(rep.residual) + " after " + std::to_string(rep.iterations) +
                           " iterations (tolerance " + std::to_string(opt_.tolerance) + ", viscosity range [" +
                           std::to_string(mu.min()) + ", " + std::to_string(mu.max()) + "])");
    scale(1.0 / rnorm, v_[0]);
    std::fill(g_.begin(), g_.end(), 0.0);
    g_[0] = rnorm;
    int k = 0;
    for (int j = 0; j < m && rep.iterations < opt_.max_iterations; ++j) {
      apply(mu, v_[j], v_[j + 1]);
      ++rep.iterations;
      for (int i = 0; i <= j; ++i) {  // modified Gram-Schmidt
        H(i, j) = dot(v_[j + 1], v_[i]);
        axpy(-H(i, j), v_[i], v_[j + 1]);
      }
      H(j + 1, j) = std::sqrt(dot(v_[j + 1], v_[j + 1]));
      if (H(j + 1, j) > 0) scale(1.0 / H(j + 1, j), v_[j + 1]);
      for (int i = 0; i < j; ++i) {  // previous Givens rotations
        const double t = cs_[i] * H(i, j) + sn_[i] * H(i + 1, j);
        H(i + 1, j) = -sn_[i] * H(i, j) + cs_[i] * H(i + 1, j);
        H(i, j) = t;
      }
      const double r = std::hypot(H(j, j), H(j + 1, j));
      cs_[j] = H(j, j) / r;
      sn_[j] = H(j + 1, j) / r;
      H(j, j) = r;
      H(j + 1, j) = 0;
      g_[j + 1] = -sn_[j] * g_[j];
      g_[j] *= cs_[j];
      k = j + 1;
      if (std::abs(g_[j + 1]) <= opt_.tolerance * bnorm) break;
    }
    for (int i = k - 1; i >= 0; --i) {  // back substitution H y = g
      double s = g_[i];
      for (int l = i + 1; l < k; ++l) s -= H(i, l) * y_[l];
      y_[i] = s / H(i, i);
    }
    for (int i = 0; i < k; ++i) axpy(y_[i], v_[i], x_);
  }
  // Final consistent pair: u' = S0(b0 + K x), with its pressure.
  viscous_stress_divergence(g, mu, x_, 0.0, 0.0, k_);
  laplacian(g, x_, 0.0, 0.0, lap_);
  axpy(-mu0_, lap_, k_);
  scale(beta_, k_);
  axpy(1.0, b0_, k_);
  s0_.solve_perturbation(k_, out.u, out.p);
  for (int j = 0; j < g.ny; ++j) {
    const double y = g.y(Location::x_face, j);
    double* u = out.u.x.data() + g.index(j, 0, 0);
    for (std::size_t q = 0; q < g.plane(); ++q) u[q] += y;
  }
  return rep;
}

}  // namespace capsflow::fluid
