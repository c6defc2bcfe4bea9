#include "capsflow/fluid/viscosity.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "capsflow/core/error.hpp"
#include "capsflow/core/mpi_session.hpp"
#include "capsflow/fluid/operators.hpp"
#include "capsflow/fluid/row_loop.hpp"

namespace capsflow::fluid {
namespace {

inline int up(int i, int n) { return i + 1 == n ? 0 : i + 1; }
inline int dn(int i, int n) { return i == 0 ? n - 1 : i - 1; }
inline bool worth_threads(const Grid& g) { return g.plane() * static_cast<std::size_t>(g.ny) >= 32768; }
using detail::periodic_row;

}  // namespace

LevelSpan LevelSpan::slab(const Grid& g, const Slab& s, int first) {
  const int top = s.nj > 0 && s.holds_top_wall(g) ? 1 : 0;
  return {first, s.j0, {s.j0, s.j0 + s.nj}, {s.j0, s.j0 + s.nj + top}};
}

LevelSpan LevelSpan::slab_viscosity(const Slab& s, int first) {
  return {first, first, {s.j0, s.j0 + s.nj}, {s.j0, s.nj > 0 ? s.j0 + s.nj + 1 : s.j0}};
}

ViscosityField::ViscosityField(const Grid& g)
    : centre(g.size(Location::centre), 1.0),
      xy(g.size(Location::y_face), 1.0),
      xz(g.size(Location::centre), 1.0),
      yz(g.size(Location::y_face), 1.0) {}

ViscosityField::ViscosityField(const Grid& g, int centre_levels) {
  const std::size_t c = g.plane() * static_cast<std::size_t>(centre_levels);
  const std::size_t f = centre_levels > 0 ? c + g.plane() : 0;
  centre.assign(c, 1.0);
  xz.assign(c, 1.0);
  xy.assign(f, 1.0);
  yz.assign(f, 1.0);
}

ViscosityField ViscosityField::from_indicator(const Grid& g, const RealArray& ind, double lambda) {
  ViscosityField m(g);
  m.assign_indicator(g, ind, lambda);
  return m;
}

void ViscosityField::assign_indicator(const Grid& g, const RealArray& ind, double lambda) {
  assign_indicator(g, ind, lambda, LevelSpan::whole(g));
}

void ViscosityField::assign_indicator(const Grid& g, const RealArray& ind, double lambda, const LevelSpan& span) {
  if (!(lambda > 0)) throw ConfigError("viscosity ratio must be positive, got " + std::to_string(lambda));
  if (ind.size() != centre.size()) throw std::logic_error("ViscosityField::assign_indicator: indicator and mu of other levels");
  ViscosityField& m = *this;
  for (std::size_t q = 0; q < m.centre.size(); ++q) m.centre[q] = 1.0 + (lambda - 1.0) * ind[q];
  const RealArray& c = m.centre;
  auto at = [&g, f = span.first](int j, int i, int k) { return g.index(j - f, i, k); };
  for (int j = span.faces.begin; j < span.faces.end; ++j)
    for (int i = 0; i < g.nx; ++i)
      for (int k = 0; k < g.nz; ++k) {
        // xy-edge (x-face i, y-face j): centres (i-1, i) x (j-1, j), only those inside the walls.
        // yz-edge (y-face j, z-face k): centres (j-1, j) x (k-1, k).
        double sxy = 0, syz = 0;
        int n = 0;
        for (int jj : {j - 1, j}) {
          if (jj < 0 || jj >= g.ny) continue;
          sxy += c[at(jj, i, k)] + c[at(jj, dn(i, g.nx), k)];
          syz += c[at(jj, i, k)] + c[at(jj, i, dn(k, g.nz))];
          n += 2;
        }
        m.xy[at(j, i, k)] = sxy / n;
        m.yz[at(j, i, k)] = syz / n;
      }
  for (int j = span.cells.begin; j < span.cells.end; ++j)
    for (int i = 0; i < g.nx; ++i)
      for (int k = 0; k < g.nz; ++k)  // xz-edge (x-face i, z-face k) at centre level j
        m.xz[at(j, i, k)] = 0.25 * (c[at(j, i, k)] + c[at(j, dn(i, g.nx), k)] + c[at(j, i, dn(k, g.nz))] +
                                    c[at(j, dn(i, g.nx), dn(k, g.nz))]);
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
  viscous_stress_divergence(g, mu, {vel.x.data(), vel.y.data(), vel.z.data()}, ub, ut,
                            {out.x.data(), out.y.data(), out.z.data()}, LevelSpan::whole(g));
}

void viscous_stress_divergence(const Grid& g, const ViscosityField& mu, const std::array<const double*, 3>& vel,
                               double ub, double ut, const std::array<double*, 3>& out, const LevelSpan& span) {
  // Stresses on the staggered points (tau_xx, tau_yy, tau_zz at centres, tau_xy, tau_xz, tau_yz on
  // edges), differenced back to the faces; du/dy and dw/dy on a wall face through the ghost value,
  // 2 (u_0 - u_wall)/hy. Row pointers and branch-free wall masks so each z-row vectorises.
  const int nx = g.nx, ny = g.ny, nz = g.nz;
  const double ihx = 1 / g.hx, ihy = 1 / g.hy, ihz = 1 / g.hz;
  const double *U = vel[0], *V = vel[1], *W = vel[2];
  const double *Mc = mu.centre.data(), *Mxy = mu.xy.data(), *Mxz = mu.xz.data(), *Myz = mu.yz.data();
  const int first = span.first, out_first = span.out_first;
  auto row = [&g, first](const double* base, int j, int i) { return base + g.index(j - first, i, 0); };
  const ItemRange cells = span.cells, faces = span.faces;
  const int lo = std::min(cells.begin, faces.begin), hi = std::max(cells.end, faces.end);
#pragma omp parallel for schedule(static) if (worth_threads(g))
  for (int j = lo; j < hi; ++j) {
    const bool bot = j == 0, top = j + 1 >= ny;
    const double nb = bot ? 0.0 : 1.0, nt = top ? 0.0 : 1.0;
    for (int i = 0; i < nx; ++i) {
      const int ip = up(i, nx), im = dn(i, nx);
      const std::size_t o = g.index(j - out_first, i, 0);
      if (j >= cells.begin && j < cells.end) {
        const double *Uc = row(U, j, i), *Uip = row(U, j, ip), *Uim = row(U, j, im);
        const double *Ujm = bot ? Uc : row(U, j - 1, i), *Ujp = top ? Uc : row(U, j + 1, i);
        const double *Vj = row(V, j, i), *Vjim = row(V, j, im), *Vjp = row(V, j + 1, i), *Vjpim = row(V, j + 1, im);
        const double *Wc = row(W, j, i), *Wim = row(W, j, im), *Wip = row(W, j, ip);
        const double *Wjm = bot ? Wc : row(W, j - 1, i), *Wjp = top ? Wc : row(W, j + 1, i);
        const double *Mcc = row(Mc, j, i), *Mcim = row(Mc, j, im), *Mxyb = row(Mxy, j, i), *Mxyt = row(Mxy, j + 1, i);
        const double *Mxzc = row(Mxz, j, i), *Mxzip = row(Mxz, j, ip), *Myzb = row(Myz, j, i), *Myzt = row(Myz, j + 1, i);
        double *ox = out[0] + o, *oz = out[2] + o;
        periodic_row(nz, [=](int k, int km, int kp) __attribute__((always_inline)) {
          const double uc = Uc[k], wc = Wc[k];
          const double txx_c = 2 * Mcc[k] * (Uip[k] - uc) * ihx, txx_m = 2 * Mcim[k] * (uc - Uim[k]) * ihx;
          const double dyu_t = (nt * (Ujp[k] - uc) + (1 - nt) * 2 * (ut - uc)) * ihy;
          const double dyu_b = (nb * (uc - Ujm[k]) + (1 - nb) * 2 * (uc - ub)) * ihy;
          const double txy_t = Mxyt[k] * (dyu_t + (Vjp[k] - Vjpim[k]) * ihx);
          const double txy_b = Mxyb[k] * (dyu_b + (Vj[k] - Vjim[k]) * ihx);
          const double txz_p = Mxzc[kp] * ((Uc[kp] - uc) * ihz + (Wc[kp] - Wim[kp]) * ihx);
          const double txz_k = Mxzc[k] * ((uc - Uc[km]) * ihz + (wc - Wim[k]) * ihx);
          ox[k] = (txx_c - txx_m) * ihx + (txy_t - txy_b) * ihy + (txz_p - txz_k) * ihz;
          const double txz_ip = Mxzip[k] * ((Uip[k] - Uip[km]) * ihz + (Wip[k] - wc) * ihx);
          const double dyw_t = (nt * (Wjp[k] - wc) - (1 - nt) * 2 * wc) * ihy;
          const double dyw_b = (nb * (wc - Wjm[k]) + (1 - nb) * 2 * wc) * ihy;
          const double tyz_t = Myzt[k] * ((Vjp[k] - Vjp[km]) * ihz + dyw_t);
          const double tyz_b = Myzb[k] * ((Vj[k] - Vj[km]) * ihz + dyw_b);
          const double tzz_c = 2 * Mcc[k] * (Wc[kp] - wc) * ihz, tzz_m = 2 * Mcc[km] * (wc - Wc[km]) * ihz;
          oz[k] = (txz_ip - txz_k) * ihx + (tyz_t - tyz_b) * ihy + (tzz_c - tzz_m) * ihz;
        });
      }
      if (j < faces.begin || j >= faces.end) continue;
      double* oy = out[1] + o;
      if (j == 0 || j == ny) {
        for (int k = 0; k < nz; ++k) oy[k] = 0.0;
        continue;
      }
      const double *Vc = row(V, j, i), *Vip = row(V, j, ip), *Vim = row(V, j, im), *Vjm = row(V, j - 1, i),
                   *Vjp = row(V, j + 1, i);
      const double *Uu = row(U, j, i), *Ul = row(U, j - 1, i), *Uup = row(U, j, ip), *Ulp = row(U, j - 1, ip);
      const double *Wu = row(W, j, i), *Wl = row(W, j - 1, i);
      const double *Mxyc = row(Mxy, j, i), *Mxyip = row(Mxy, j, ip), *Mcu = row(Mc, j, i), *Mcl = row(Mc, j - 1, i);
      const double* Myzc = row(Myz, j, i);
      periodic_row(nz, [=](int k, int km, int kp) __attribute__((always_inline)) {
        const double vc = Vc[k];
        const double txy_ip = Mxyip[k] * ((Uup[k] - Ulp[k]) * ihy + (Vip[k] - vc) * ihx);
        const double txy_i = Mxyc[k] * ((Uu[k] - Ul[k]) * ihy + (vc - Vim[k]) * ihx);
        const double tyy_u = 2 * Mcu[k] * (Vjp[k] - vc) * ihy, tyy_l = 2 * Mcl[k] * (vc - Vjm[k]) * ihy;
        const double tyz_p = Myzc[kp] * ((Vc[kp] - vc) * ihz + (Wu[kp] - Wl[kp]) * ihy);
        const double tyz_k = Myzc[k] * ((vc - Vc[km]) * ihz + (Wu[k] - Wl[k]) * ihy);
        oy[k] = (txy_ip - txy_i) * ihx + (tyy_u - tyy_l) * ihy + (tyz_p - tyz_k) * ihz;
      });
    }
  }
}

namespace {

void check_krylov(double mu0, const KrylovOptions& options) {
  if (!(mu0 > 0)) throw ConfigError("preconditioner viscosity mu0 must be positive");
  if (options.restart < 1 || options.max_iterations < 1 || !(options.tolerance > 0))
    throw ConfigError("Krylov options need restart >= 1, max_iterations >= 1, tolerance > 0");
}

// The whole grid as the one slab of one process.
Slab whole_slab(const Grid& g) {
  const std::size_t modes = static_cast<std::size_t>(g.nx) * (g.nz / 2 + 1);
  return Slab{1, 0, 0, g.ny, 0, modes, g.ny, modes};
}

// Per-level partial sums of a dot product on rank q: its cell levels (x, z) and its y-faces.
struct OwnRows {
  int j0, cells, faces;
};
OwnRows own_rows(const Grid& g, const Slab& s, int q) {
  const ItemRange l = s.levels_of(g, q);
  const int n = l.end - l.begin;
  return {l.begin, n, n > 0 && l.end == g.ny ? n + 1 : n};
}

}  // namespace

VariableViscositySolver::VariableViscositySolver(const Grid& grid, double alpha, double beta, double mu0,
                                                 KrylovOptions options, int threads, BaseFlow base, MPI_Comm comm)
    : grid_(grid),
      alpha_(alpha),
      beta_(beta),
      mu0_(mu0),
      base_(base),
      opt_(options),
      threads_(std::max(1, threads)),
      comm_(comm) {
  check_krylov(mu0, options);
}

VariableViscositySolver::VariableViscositySolver(const Grid& grid, double alpha, double beta, double mu0,
                                                 KrylovOptions options, int threads, Planning planning, BaseFlow base)
    : VariableViscositySolver(grid, alpha, beta, mu0, options, threads, base, MPI_COMM_NULL) {
  s0_.emplace(grid, StokesCoefficients{alpha, beta * mu0}, threads_, planning);
  slab_ = whole_slab(grid);
  span_ = LevelSpan::whole(grid);
  centre_levels_ = grid.ny;
  allocate(grid, slab_);
}

VariableViscositySolver::VariableViscositySolver(const Grid& grid, double alpha, double beta, double mu0,
                                                 KrylovOptions options, MPI_Comm comm, int threads, Planning planning,
                                                 BaseFlow base)
    : VariableViscositySolver(grid, alpha, beta, mu0, options, threads, base, comm) {
  slab_s0_.emplace(grid, StokesCoefficients{alpha, beta * mu0}, comm, threads_, planning);
  slab_ = slab_s0_->slab();
  const Location at[3] = {Location::x_face, Location::y_face, Location::z_face};
  for (int d = 0; d < 3; ++d) halo_[d].emplace(grid, slab_, comm, at[d], 1, 1);
  span_ = LevelSpan::slab(grid, slab_, halo_[0]->first());
  centre_levels_ = slab_.nj > 0 ? halo_[0]->levels() : 0;
  allocate(grid, slab_);
  own_partials_.resize(3 * static_cast<std::size_t>(slab_.nj) + 1);
  gather_counts_.resize(static_cast<std::size_t>(slab_.ranks));
  gather_offsets_.resize(static_cast<std::size_t>(slab_.ranks));
  int offset = 0;
  for (int q = 0; q < slab_.ranks; ++q) {
    const OwnRows r = own_rows(grid, slab_, q);
    gather_counts_[q] = 2 * r.cells + r.faces;
    gather_offsets_[q] = offset;
    offset += gather_counts_[q];
  }
  gathered_.resize(static_cast<std::size_t>(offset));
}

void VariableViscositySolver::allocate(const Grid& g, const Slab& s) {
  auto vector = [&] { return comm_ == MPI_COMM_NULL ? StaggeredVector(g) : slab_vector(g, s); };
  v_.reserve(opt_.restart + 1);
  for (int i = 0; i <= opt_.restart; ++i) v_.push_back(vector());
  x_ = vector();
  k_ = vector();
  b0_ = vector();
  dmu_ = ViscosityField(g, centre_levels_);
  p_.assign(s.size(g, Location::centre), 0.0);
  partials_.assign(3 * static_cast<std::size_t>(g.ny) + 1, 0.0);
  const std::size_t m = opt_.restart;
  h_.assign((m + 1) * m, 0.0);
  cs_.assign(m, 0.0);
  sn_.assign(m, 0.0);
  g_.assign(m + 1, 0.0);
  y_.assign(m, 0.0);
}

double VariableViscositySolver::communication_seconds() const {
  return slab_s0_ ? slab_s0_->communication_seconds() + halo_seconds_ + gather_seconds_ : 0.0;
}

void VariableViscositySolver::precondition(const StaggeredVector& f, StaggeredVector& u, RealArray& p) {
  if (s0_) s0_->solve_perturbation(f, u, p);
  else slab_s0_->solve_perturbation(f, u, p);
}

// out = Div[mu (Grad x + Grad x^T)] on this rank's levels, with x's halo from the neighbours.
void VariableViscositySolver::stress(const ViscosityField& mu, const StaggeredVector& x, double ub, double ut,
                                     StaggeredVector& out) {
  if (!slab_s0_) {
    viscous_stress_divergence(grid_, mu, x, ub, ut, out);
    return;
  }
  const double start = MPI_Wtime();
  halo_[0]->fill(x.x, ghosted_[0]);
  halo_[1]->fill(x.y, ghosted_[1]);
  halo_[2]->fill(x.z, ghosted_[2]);
  halo_seconds_ += MPI_Wtime() - start;
  viscous_stress_divergence(grid_, mu, {ghosted_[0].data(), ghosted_[1].data(), ghosted_[2].data()}, ub, ut,
                            {out.x.data(), out.y.data(), out.z.data()}, span_);
}

// The sum of x[q] y[q] over one level in a fixed order that vectorises: 16 interleaved partial
// sums (element q in lane q mod 16), then the lanes added pairwise. A single running sum is a
// chain of dependent additions (4 cycles each here): at 64^3 a dot product took 1 ms, and GMRES
// makes about 10 per iteration (20 % of a step at lambda = 5; docs/performance.md).
inline double level_dot(const double* x, const double* y, std::size_t n) {
  constexpr std::size_t kLanes = 16;
  double lane[kLanes] = {};
  std::size_t q = 0;
  for (; q + kLanes <= n; q += kLanes)
    for (std::size_t l = 0; l < kLanes; ++l) lane[l] += x[q + l] * y[q + l];
  for (; q < n; ++q) lane[q % kLanes] += x[q] * y[q];
  for (std::size_t w = kLanes / 2; w >= 1; w /= 2)
    for (std::size_t l = 0; l < w; ++l) lane[l] += lane[l + w];
  return lane[0];
}

// Per-level partial sums part[l] = level(l, row pointers of a and b) over this rank's levels (x
// cells, y faces, z cells), added in the whole grid's level order: bitwise independent of the
// thread count and, on slabs, of the number of ranks.
template <class Vector, class Level>
double VariableViscositySolver::level_sums(Vector& a, const StaggeredVector& b, Level&& level) const {
  const Grid& g = grid_;
  const int cells = span_.cells.end - span_.cells.begin, faces = span_.faces.end - span_.faces.begin;
  const int levels = 2 * cells + faces;
  std::vector<double>& part = slab_s0_ ? own_partials_ : partials_;
#pragma omp parallel for schedule(static) num_threads(threads_) if (worth_threads(g))
  for (int l = 0; l < levels; ++l) {
    decltype(&a.x) pa;  // (a's rows writable when a is: axpy_dot updates them)
    const RealArray* pb;
    int r = l;
    if (l < cells) { pa = &a.x; pb = &b.x; }
    else if (l < cells + faces) { pa = &a.y; pb = &b.y; r = l - cells; }
    else { pa = &a.z; pb = &b.z; r = l - cells - faces; }
    const std::size_t at = static_cast<std::size_t>(r) * g.plane();
    part[l] = level(l, r, pa->data() + at, pb->data() + at);
  }
  if (slab_s0_) {  // every rank's partial sums, placed at their levels of the whole grid
    const double start = MPI_Wtime();
    mpi_check(MPI_Allgatherv(own_partials_.data(), levels, MPI_DOUBLE, gathered_.data(), gather_counts_.data(),
                             gather_offsets_.data(), MPI_DOUBLE, comm_),
              "MPI_Allgatherv (GMRES dot product)");
    gather_seconds_ += MPI_Wtime() - start;
    for (int q = 0; q < slab_.ranks; ++q) {
      const OwnRows r = own_rows(g, slab_, q);
      const double* from = gathered_.data() + gather_offsets_[q];
      std::copy(from, from + r.cells, partials_.begin() + r.j0);
      std::copy(from + r.cells, from + r.cells + r.faces, partials_.begin() + g.ny + r.j0);
      std::copy(from + r.cells + r.faces, from + 2 * r.cells + r.faces, partials_.begin() + 2 * g.ny + 1 + r.j0);
    }
  }
  double s = 0;
  for (double p : partials_) s += p;
  return s;
}

double VariableViscositySolver::dot(const StaggeredVector& a, const StaggeredVector& b) const {
  const std::size_t n = grid_.plane();
  return level_sums(a, b, [n](int, int, const double* x, const double* y) { return level_dot(x, y, n); });
}

// One step of modified Gram-Schmidt and the next one's projection in one pass: w += alpha x, then
// dot(w, b) (b may be w), each level updated and then summed. The same bits as axpy then dot.
double VariableViscositySolver::axpy_dot(double alpha, const StaggeredVector& x, StaggeredVector& w,
                                         const StaggeredVector& b) const {
  const std::size_t n = grid_.plane();
  const int cells = span_.cells.end - span_.cells.begin;
  const double s = level_sums(w, b, [&](int l, int r, double* wr, const double* br) {
    const RealArray& xs = l < cells ? x.x : l < cells + span_.faces.end - span_.faces.begin ? x.y : x.z;
    const double* xr = xs.data() + static_cast<std::size_t>(r) * n;
#pragma omp simd
    for (std::size_t q = 0; q < n; ++q) wr[q] += alpha * xr[q];
    return level_dot(wr, br, n);
  });
  // A slab's copy of the face above it is not one of its levels: updated, not summed.
  const std::size_t faces = static_cast<std::size_t>(span_.faces.end - span_.faces.begin);
  for (std::size_t q = faces * n; q < w.y.size(); ++q) w.y[q] += alpha * x.y[q];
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

void VariableViscositySolver::coupling(const StaggeredVector& x) {
  // K x = beta [V_mu(x) - mu0 Lap_h x] = beta V_{mu - mu0}(x) + beta mu0 Grad(Div x): the gradient
  // term is round-off for divergence-free x and is absorbed by the pressure of S0 anyway, so one
  // stencil with mu - mu0 gives the same S0(K x).
  stress(dmu_, x, 0.0, 0.0, k_);
  scale(beta_, k_);
}

void VariableViscositySolver::apply(const StaggeredVector& x, StaggeredVector& y) {
  coupling(x);
  precondition(k_, y, p_);
  for (auto [px, py] : {std::pair{&x.x, &y.x}, {&x.y, &y.y}, {&x.z, &y.z}}) {  // y = x - S0(K x)
    const std::size_t n = px->size();
    const double* xs = px->data();
    double* ys = py->data();
#pragma omp parallel for simd schedule(static) num_threads(threads_) if (n >= 32768)
    for (std::size_t q = 0; q < n; ++q) ys[q] = xs[q] - ys[q];
  }
}

KrylovReport VariableViscositySolver::solve(const ViscosityField& mu, const StaggeredVector& f, FlowField& out) {
  const Grid& g = grid_;
  const int m = opt_.restart;
  if (mu.centre.size() != dmu_.centre.size() || mu.xy.size() != dmu_.xy.size())
    throw std::logic_error("VariableViscositySolver::solve: mu does not hold the solver's levels");
  for (auto [d, src] : {std::pair{&dmu_.centre, &mu.centre}, {&dmu_.xy, &mu.xy}, {&dmu_.xz, &mu.xz}, {&dmu_.yz, &mu.yz}})
    for (std::size_t q = 0; q < d->size(); ++q) (*d)[q] = (*src)[q] - mu0_;
  // The first iterate: 0, or the perturbation u - U of the flow `out` holds (the last step's
  // solution, close to this one's: fewer iterations); taken before set_walls overwrites it.
  const bool guess = opt_.guess_from_flow;
  if (guess) take_guess(out);
  else
    for (RealArray* a : {&x_.x, &x_.y, &x_.z}) std::fill(a->begin(), a->end(), 0.0);
  // b0 = f + beta V_mu(U): the walls' linear flow U is not a solution when mu varies.
  if (!slab_s0_) {
    set_walls(g, base_, out);
    viscous_stress_divergence(g, mu, out.u, base_.u_bottom(g.ly), base_.u_top(g.ly), b0_);
  } else {  // U on the halo's levels directly: it is known everywhere
    for (int d = 0; d < 3; ++d) ghosted_[d].assign(halo_[d]->size(), 0.0);
    for (int r = 0; r < (slab_.nj > 0 ? halo_[0]->levels() : 0); ++r)
      std::fill_n(ghosted_[0].begin() + static_cast<std::ptrdiff_t>(r * g.plane()), g.plane(),
                  base_.walls(g.y(Location::x_face, halo_[0]->first() + r)));
    viscous_stress_divergence(g, mu, {ghosted_[0].data(), ghosted_[1].data(), ghosted_[2].data()}, base_.u_bottom(g.ly),
                              base_.u_top(g.ly), {b0_.x.data(), b0_.y.data(), b0_.z.data()}, span_);
  }
  scale(beta_, b0_);
  axpy(1.0, f, b0_);

  KrylovReport rep;
  // The tolerance is relative to |S0 b0| whatever the first iterate (the residual of x = 0).
  double bnorm = -1;
  if (guess) {
    precondition(b0_, v_[0], p_);
    bnorm = std::sqrt(dot(v_[0], v_[0]));
    if (bnorm == 0)  // the solution is 0, whatever the guess
      for (RealArray* a : {&x_.x, &x_.y, &x_.z}) std::fill(a->begin(), a->end(), 0.0);
  }
  bool x_is_zero = !guess || bnorm == 0;
  auto H = [&](int i, int j) -> double& { return h_[static_cast<std::size_t>(j) * (m + 1) + i]; };
  for (;;) {
    // Residual of (I - S0 K) x = S0 b0:  S0(b0 + K x) - x.
    if (x_is_zero) {
      if (!guess) precondition(b0_, v_[0], p_);  // (with a guess, v_[0] holds S0 b0 = 0 already)
      x_is_zero = false;
    } else {
      coupling(x_);
      axpy(1.0, b0_, k_);
      precondition(k_, v_[0], p_);
      axpy(-1.0, x_, v_[0]);
    }
    const double rnorm = std::sqrt(dot(v_[0], v_[0]));
    if (bnorm < 0) bnorm = rnorm;
    rep.residual = bnorm > 0 ? rnorm / bnorm : 0.0;
    if (bnorm == 0 || rnorm <= opt_.tolerance * bnorm) break;
    if (rep.iterations >= opt_.max_iterations) throw_not_converged(mu, rep);
    scale(1.0 / rnorm, v_[0]);
    std::fill(g_.begin(), g_.end(), 0.0);
    g_[0] = rnorm;
    int k = 0;
    for (int j = 0; j < m && rep.iterations < opt_.max_iterations; ++j) {
      apply(v_[j], v_[j + 1]);
      ++rep.iterations;
      // Modified Gram-Schmidt: w = v_{j+1} loses its part along v_0, ..., v_j in turn, each
      // update fused with the next projection (the last one with |w|^2).
      StaggeredVector& w = v_[j + 1];
      H(0, j) = dot(w, v_[0]);
      for (int i = 0; i < j; ++i) H(i + 1, j) = axpy_dot(-H(i, j), v_[i], w, v_[i + 1]);
      H(j + 1, j) = std::sqrt(axpy_dot(-H(j, j), v_[j], w, w));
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
  coupling(x_);
  axpy(1.0, b0_, k_);
  precondition(k_, out.u, out.p);
  for (int j = span_.cells.begin; j < span_.cells.end; ++j) {
    const double y = base_.walls(g.y(Location::x_face, j));
    double* u = out.u.x.data() + g.index(j - span_.out_first, 0, 0);
    for (std::size_t q = 0; q < g.plane(); ++q) u[q] += y;
  }
  return rep;
}

void VariableViscositySolver::take_guess(const FlowField& out) {
  const Grid& g = grid_;
  if (out.u.x.size() != x_.x.size() || out.u.y.size() != x_.y.size() || out.u.z.size() != x_.z.size())
    throw std::logic_error("VariableViscositySolver::solve: the flow does not hold the solver's levels");
  std::copy(out.u.y.begin(), out.u.y.end(), x_.y.begin());
  std::copy(out.u.z.begin(), out.u.z.end(), x_.z.begin());
  for (int j = span_.cells.begin; j < span_.cells.end; ++j) {
    const double y = base_.walls(g.y(Location::x_face, j));
    const std::size_t at = g.index(j - span_.out_first, 0, 0);
    for (std::size_t q = 0; q < g.plane(); ++q) x_.x[at + q] = out.u.x[at + q] - y;
  }
}

void VariableViscositySolver::throw_not_converged(const ViscosityField& mu, const KrylovReport& rep) const {
  double range[2] = {-mu.min(), mu.max()};  // on slabs the whole grid's, so that every rank says the same
  if (slab_s0_)
    mpi_check(MPI_Allreduce(MPI_IN_PLACE, range, 2, MPI_DOUBLE, MPI_MAX, comm_), "MPI_Allreduce (viscosity range)");
  throw NumericalError("variable-viscosity GMRES did not converge: relative residual " + std::to_string(rep.residual) +
                       " after " + std::to_string(rep.iterations) + " iterations (tolerance " +
                       std::to_string(opt_.tolerance) + ", viscosity range [" + std::to_string(-range[0]) + ", " +
                       std::to_string(range[1]) + "])");
}

}  // namespace capsflow::fluid
