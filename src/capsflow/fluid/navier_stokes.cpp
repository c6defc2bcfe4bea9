#include "capsflow/fluid/navier_stokes.hpp"

#include <algorithm>

#include "capsflow/core/error.hpp"
#include "capsflow/fluid/operators.hpp"

namespace capsflow::fluid {
namespace {

StokesCoefficients crank_nicolson(double re, double dt) {
  if (!(re > 0)) throw ConfigError("Navier-Stokes solver needs Re > 0 (use the Stokes solver for Re = 0)");
  if (!(dt > 0)) throw ConfigError("Navier-Stokes solver needs a positive time step");
  return {re / dt, 0.5};
}

}  // namespace

NavierStokes::NavierStokes(const Grid& grid, double re, double dt, int threads, Planning planning)
    : grid_(grid),
      re_(re),
      dt_(dt),
      stokes_(grid, crank_nicolson(re, dt), threads, planning),
      flow_(grid),
      adv_(grid),
      adv_prev_(grid),
      lap_(grid),
      rhs_(grid) {
  set_shear();
}

void NavierStokes::set_shear() {
  fluid::set_shear(grid_, flow_);
  has_prev_ = false;
  t_ = 0;
  steps_ = 0;
}

void NavierStokes::set_rest() {
  set_shear();
  std::fill(flow_.u.x.begin(), flow_.u.x.end(), 0.0);
}

void NavierStokes::step(const StaggeredVector& f) {
  const Grid& g = grid_;
  advection(g, flow_.u, adv_);
  if (!has_prev_) adv_prev_ = adv_;  // same size: copies without allocating
  laplacian(g, flow_.u, g.wall_u_bottom(), g.wall_u_top(), lap_);
  const double a = re_ / dt_;
  // rhs = (Re/dt) u' + Lap u'/2 - Re (3/2 N^n - 1/2 N^{n-1}) + f, u' = u - (y, 0, 0).
  auto build = [&](const RealArray& u, const RealArray& lap, const RealArray& n, const RealArray& np,
                   const RealArray& force, RealArray& rhs, Location l, bool base) {
    const int levels = g.levels(l);
#pragma omp parallel for schedule(static) num_threads(stokes_.threads()) if (g.plane() * levels >= 32768)
    for (int j = 0; j < levels; ++j) {
      const double ub = base ? g.y(l, j) : 0.0;
      const std::size_t o = g.index(j, 0, 0);
      for (std::size_t q = o; q < o + g.plane(); ++q)
        rhs[q] = a * (u[q] - ub) + 0.5 * lap[q] - re_ * (1.5 * n[q] - 0.5 * np[q]) + force[q];
    }
  };
  build(flow_.u.x, lap_.x, adv_.x, adv_prev_.x, f.x, rhs_.x, Location::x_face, true);
  build(flow_.u.y, lap_.y, adv_.y, adv_prev_.y, f.y, rhs_.y, Location::y_face, false);
  build(flow_.u.z, lap_.z, adv_.z, adv_prev_.z, f.z, rhs_.z, Location::z_face, false);
  stokes_.solve_perturbation(rhs_, flow_.u, flow_.p);
  for (int j = 0; j < g.ny; ++j) {
    const double y = g.y(Location::x_face, j);
    double* u = flow_.u.x.data() + g.index(j, 0, 0);
    for (std::size_t q = 0; q < g.plane(); ++q) u[q] += y;
  }
  std::swap(adv_prev_, adv_);  // N^n becomes N^{n-1}; swapping vectors moves no data
  has_prev_ = true;
  t_ += dt_;
  ++steps_;
}

}  // namespace capsflow::fluid
