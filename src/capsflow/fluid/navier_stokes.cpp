#include "capsflow/fluid/navier_stokes.hpp"

#include <algorithm>

#include "capsflow/core/error.hpp"
#include "capsflow/fluid/momentum_rhs.hpp"
#include "capsflow/fluid/operators.hpp"
#include "capsflow/fluid/row_loop.hpp"

namespace capsflow::fluid {
StokesCoefficients implicit_part(double re, double dt, double beta) {
  if (!(re > 0)) throw ConfigError("Navier-Stokes solver needs Re > 0 (use the Stokes solver for Re = 0)");
  if (!(dt > 0)) throw ConfigError("Navier-Stokes solver needs a positive time step");
  if (beta != 0.5 && beta != 1.0) throw ConfigError("Navier-Stokes implicitness must be 1/2 (Crank-Nicolson) or 1 (backward Euler)");
  return {re / dt, beta};
}

double viscous_implicitness(ViscousScheme scheme, double re, double dt, double h) {
  switch (scheme) {
    case ViscousScheme::crank_nicolson: return 0.5;
    case ViscousScheme::backward_euler: return 1.0;
    case ViscousScheme::automatic: break;
  }
  return dt <= re * h * h ? 0.5 : 1.0;
}

NavierStokes::NavierStokes(const Grid& grid, double re, double dt, int threads, Planning planning, double implicitness,
                           BaseFlow base)
    : grid_(grid),
      re_(re),
      dt_(dt),
      beta_(implicitness),
      base_(base),
      stokes_(grid, implicit_part(re, dt, implicitness), threads, planning),
      flow_(grid),
      adv_(grid),
      adv_prev_(grid) {
  set_laminar();
}

void NavierStokes::set_laminar() {
  fluid::set_laminar(grid_, base_, flow_);
  has_prev_ = false;
  t_ = 0;
  steps_ = 0;
}

void NavierStokes::set_rest() {
  set_laminar();
  std::fill(flow_.u.x.begin(), flow_.u.x.end(), 0.0);
}

namespace {

inline double sq(double a) { return a * a; }

using detail::periodic_row;

}  // namespace

// One fused pass per component: N^n = Div(u u) (kept for the next step), Lap u, and
//   rhs = (Re/dt) u' + (1 - beta) Lap u' - Re (3/2 N^n - 1/2 N^{n-1}) + f,
// written over N^{n-1} (each point reads its N^{n-1} before writing its rhs): one stream less.
// Same stencils as operators.hpp (advection, laplacian), written with row pointers; fusing them
// reads u once instead of three times.
void momentum_rhs(const Grid& g, const MomentumRhs& m) {
  const int nx = g.nx, ny = g.ny, nz = g.nz;
  const double ihx = 1 / g.hx, ihy = 1 / g.hy, ihz = 1 / g.hz;
  const double ihx2 = ihx * ihx, ihy2 = ihy * ihy, ihz2 = ihz * ihz;
  const double a = m.re / m.dt, re = m.re, explicit_part = 1.0 - m.implicitness;
  // AB2 weights; the first step has no N^{n-1} and uses N^n alone (the N^{n-1} arrays are finite: zeros).
  const double c1 = m.has_previous ? 1.5 : 1.0, c0 = m.has_previous ? 0.5 : 0.0;
  const BaseFlow& flow_base = m.base;
  const double ubw = flow_base.u_bottom(g.ly), utw = flow_base.u_top(g.ly);
  const double *U = m.velocity[0], *V = m.velocity[1], *W = m.velocity[2];
  const int vfirst = m.velocity_first, ofirst = m.out_first;
  auto row = [&](const double* base, int j, int i) { return base + g.index(j - vfirst, i, 0); };
  auto combine = [&](double u_pert, double lap, double n, double np, double force) __attribute__((always_inline)) {
    return a * u_pert + explicit_part * lap - re * (c1 * n - c0 * np) + force;
  };
  const bool threads = g.plane() * static_cast<std::size_t>(ny) >= 32768;
#pragma omp parallel for schedule(static) num_threads(m.threads) if (threads)
  for (int j = m.first_level; j <= m.last_level; ++j) {
    const bool bot = j == 0, top = j + 1 >= ny;  // for centre levels: touching a wall
    // Branch-free wall handling (so the rows vectorise): nb, nt are 0 next to a wall, 1 elsewhere.
    const double nb = bot ? 0.0 : 1.0, nt = top ? 0.0 : 1.0;
    for (int i = 0; i < nx; ++i) {
      const int ip = i + 1 == nx ? 0 : i + 1, im = i == 0 ? nx - 1 : i - 1;
      const std::size_t o = g.index(j - ofirst, i, 0);
      if (j < ny) {
        // x-momentum at x-faces, z-momentum at z-faces (centre levels j).
        const double *Uc = row(U, j, i), *Uip = row(U, j, ip), *Uim = row(U, j, im);
        const double *Ujm = bot ? Uc : row(U, j - 1, i), *Ujp = top ? Uc : row(U, j + 1, i);
        const double *Vj = row(V, j, i), *Vjim = row(V, j, im), *Vjp = row(V, j + 1, i), *Vjpim = row(V, j + 1, im);
        const double *Wc = row(W, j, i), *Wim = row(W, j, im), *Wip = row(W, j, ip);
        const double *Wjm = bot ? Wc : row(W, j - 1, i), *Wjp = top ? Wc : row(W, j + 1, i);
        const double *Uipr = Uip;
        const double ybase = flow_base.walls(g.y(Location::x_face, j));  // the perturbation is about c + s y
        double *nxo = m.advection[0] + o, *rxo = m.rhs[0] + o;  // rhs in place of N^{n-1}
        const double *npx = m.rhs[0] + o, *fx = m.force[0] + o;
        double *nzo = m.advection[2] + o, *rzo = m.rhs[2] + o;
        const double *npz = m.rhs[2] + o, *fz = m.force[2] + o;
        periodic_row(nz, [=](int k, int km, int kp) __attribute__((always_inline)) {
          const double uc = Uc[k];
          const double fxy_t = nt * 0.25 * (uc + Ujp[k]) * (Vjpim[k] + Vjp[k]);
          const double fxy_b = nb * 0.25 * (Ujm[k] + uc) * (Vjim[k] + Vj[k]);
          const double fxz_p = 0.25 * (uc + Uc[kp]) * (Wim[kp] + Wc[kp]);
          const double fxz_m = 0.25 * (Uc[km] + uc) * (Wim[k] + Wc[k]);
          const double nxv = (sq(0.5 * (uc + Uip[k])) - sq(0.5 * (Uim[k] + uc))) * ihx + (fxy_t - fxy_b) * ihy +
                             (fxz_p - fxz_m) * ihz;
          const double ub = nb * Ujm[k] + (1 - nb) * (2 * ubw - uc), ut = nt * Ujp[k] + (1 - nt) * (2 * utw - uc);
          const double lapx = (Uip[k] - 2 * uc + Uim[k]) * ihx2 + (ut - 2 * uc + ub) * ihy2 +
                              (Uc[kp] - 2 * uc + Uc[km]) * ihz2;
          nxo[k] = nxv;
          rxo[k] = combine(uc - ybase, lapx, nxv, npx[k], fx[k]);

          const double wc = Wc[k];
          const double fxz_ip = 0.25 * (Uipr[km] + Uipr[k]) * (wc + Wip[k]);
          const double fyz_t = nt * 0.25 * (Vjp[km] + Vjp[k]) * (wc + Wjp[k]);
          const double fyz_b = nb * 0.25 * (Vj[km] + Vj[k]) * (Wjm[k] + wc);
          const double nzv = (fxz_ip - fxz_m) * ihx + (fyz_t - fyz_b) * ihy +
                             (sq(0.5 * (wc + Wc[kp])) - sq(0.5 * (Wc[km] + wc))) * ihz;
          const double wb = nb * Wjm[k] - (1 - nb) * wc, wt = nt * Wjp[k] - (1 - nt) * wc;
          const double lapz = (Wip[k] - 2 * wc + Wim[k]) * ihx2 + (wt - 2 * wc + wb) * ihy2 +
                              (Wc[kp] - 2 * wc + Wc[km]) * ihz2;
          nzo[k] = nzv;
          rzo[k] = combine(wc, lapz, nzv, npz[k], fz[k]);
        });
      }
      // y-momentum at interior y-faces j (walls: no equation).
      double *nyo = m.advection[1] + o, *ryo = m.rhs[1] + o;
      if (j == 0 || j == ny) {
        for (int k = 0; k < nz; ++k) nyo[k] = ryo[k] = 0.0;
        continue;
      }
      const double *Vc = row(V, j, i), *Vip = row(V, j, ip), *Vim = row(V, j, im), *Vjm = row(V, j - 1, i),
                   *Vjp = row(V, j + 1, i);
      const double *Ul = row(U, j - 1, i), *Uu = row(U, j, i), *Ulp = row(U, j - 1, ip), *Uup = row(U, j, ip);
      const double *Wl = row(W, j - 1, i), *Wu = row(W, j, i);
      const double *npy = m.rhs[1] + o, *fy = m.force[1] + o;
      periodic_row(nz, [=](int k, int km, int kp) __attribute__((always_inline)) {
        const double vc = Vc[k];
        const double fxy_i = 0.25 * (Ul[k] + Uu[k]) * (Vim[k] + vc);
        const double fxy_ip = 0.25 * (Ulp[k] + Uup[k]) * (vc + Vip[k]);
        const double fyz_m = 0.25 * (Vc[km] + vc) * (Wl[k] + Wu[k]);
        const double fyz_p = 0.25 * (vc + Vc[kp]) * (Wl[kp] + Wu[kp]);
        const double nyv = (fxy_ip - fxy_i) * ihx + (sq(0.5 * (vc + Vjp[k])) - sq(0.5 * (Vjm[k] + vc))) * ihy +
                           (fyz_p - fyz_m) * ihz;
        const double lapy = (Vip[k] - 2 * vc + Vim[k]) * ihx2 + (Vjp[k] - 2 * vc + Vjm[k]) * ihy2 +
                            (Vc[kp] - 2 * vc + Vc[km]) * ihz2;
        nyo[k] = nyv;
        ryo[k] = combine(vc, lapy, nyv, npy[k], fy[k]);
      });
    }
  }
}

void NavierStokes::build_rhs(const StaggeredVector& f) {
  MomentumRhs m{re_, dt_, beta_, has_prev_, base_};
  m.velocity = {flow_.u.x.data(), flow_.u.y.data(), flow_.u.z.data()};
  m.force = {f.x.data(), f.y.data(), f.z.data()};
  m.advection = {adv_.x.data(), adv_.y.data(), adv_.z.data()};
  m.rhs = {adv_prev_.x.data(), adv_prev_.y.data(), adv_prev_.z.data()};
  m.first_level = 0;
  m.last_level = grid_.ny;
  m.threads = stokes_.threads();
  momentum_rhs(grid_, m);
}

void NavierStokes::step(const StaggeredVector& f) {
  const Grid& g = grid_;
  build_rhs(f);
  stokes_.solve_perturbation(adv_prev_, flow_.u, flow_.p);  // adv_prev_ holds the rhs now
  for (int j = 0; j < g.ny; ++j) {
    const double y = base_.walls(g.y(Location::x_face, j));
    double* u = flow_.u.x.data() + g.index(j, 0, 0);
    for (std::size_t q = 0; q < g.plane(); ++q) u[q] += y;
  }
  finish_step();
}

void NavierStokes::set_time_step(double dt, double implicitness) {
  stokes_.set_coefficients(implicit_part(re_, dt, implicitness));
  dt_ = dt;
  beta_ = implicitness;
  if (variable_) enable_variable_viscosity(variable_mu0_, variable_options_);
}

void NavierStokes::enable_variable_viscosity(double mu0, KrylovOptions options) {
  variable_mu0_ = mu0;
  variable_options_ = options;
  variable_ = std::make_unique<VariableViscositySolver>(grid_, re_ / dt_, beta_, mu0, options, stokes_.threads(),
                                                        Planning::estimate, base_);
  scratch_ = StaggeredVector(grid_);
}

KrylovReport NavierStokes::step(const StaggeredVector& f, const ViscosityField& mu) {
  if (!variable_) throw UnsupportedError("NavierStokes: call enable_variable_viscosity before a variable-viscosity step");
  const Grid& g = grid_;
  build_rhs(f);
  // The explicit part: replace (1 - beta) Lap u^n by (1 - beta) Div[mu (Grad u^n + Grad u^n^T)].
  const double explicit_part = 1.0 - beta_;
  laplacian(g, flow_.u, base_.u_bottom(g.ly), base_.u_top(g.ly), scratch_);
  StaggeredVector& rhs = adv_prev_;  // build_rhs wrote the rhs over N^{n-1}
  for (auto [r, l] : {std::pair{&rhs.x, &scratch_.x}, {&rhs.y, &scratch_.y}, {&rhs.z, &scratch_.z}})
    for (std::size_t q = 0; q < r->size(); ++q) (*r)[q] -= explicit_part * (*l)[q];
  viscous_stress_divergence(g, mu, flow_.u, base_.u_bottom(g.ly), base_.u_top(g.ly), scratch_);
  for (auto [r, l] : {std::pair{&rhs.x, &scratch_.x}, {&rhs.y, &scratch_.y}, {&rhs.z, &scratch_.z}})
    for (std::size_t q = 0; q < r->size(); ++q) (*r)[q] += explicit_part * (*l)[q];
  const KrylovReport rep = variable_->solve(mu, rhs, flow_);
  finish_step();
  return rep;
}

void NavierStokes::finish_step() {
  // N^n becomes N^{n-1}; the spent rhs buffer takes the next N. Swapping vectors moves no data.
  std::swap(adv_prev_, adv_);
  has_prev_ = true;
  t_ += dt_;
  ++steps_;
}

}  // namespace capsflow::fluid
