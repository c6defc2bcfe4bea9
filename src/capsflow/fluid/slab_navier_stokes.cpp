#include "capsflow/fluid/slab_navier_stokes.hpp"

#include <algorithm>
#include <tuple>

#include "capsflow/core/error.hpp"
#include "capsflow/fluid/momentum_rhs.hpp"
#include "capsflow/fluid/navier_stokes.hpp"
#include "capsflow/fluid/operators.hpp"

namespace capsflow::fluid {

SlabNavierStokes::SlabNavierStokes(const Grid& grid, double re, double dt, MPI_Comm comm, int threads, Planning planning,
                                   double implicitness, BaseFlow base)
    : grid_(grid),
      re_(re),
      dt_(dt),
      beta_(implicitness),
      base_(base),
      stokes_(grid, implicit_part(re, dt, implicitness), comm, threads, planning),
      flow_(slab_flow(grid, stokes_.slab())),
      adv_(slab_vector(grid, stokes_.slab())),
      adv_prev_(slab_vector(grid, stokes_.slab())),
      threads_(std::max(1, threads)),
      comm_(comm) {
  const Location at[3] = {Location::x_face, Location::y_face, Location::z_face};
  for (int d = 0; d < 3; ++d) halo_[d].emplace(grid, stokes_.slab(), comm, at[d], 1, 1);
  set_laminar();
}

void SlabNavierStokes::set_laminar() {
  fluid::set_laminar(grid_, stokes_.slab(), base_, flow_);
  has_prev_ = false;
  t_ = 0;
  steps_ = 0;
}

void SlabNavierStokes::set_rest() {
  set_laminar();
  std::fill(flow_.u.x.begin(), flow_.u.x.end(), 0.0);
}

void SlabNavierStokes::set_time_step(double dt, double implicitness) {
  stokes_.set_coefficients(implicit_part(re_, dt, implicitness));
  dt_ = dt;
  beta_ = implicitness;
  if (variable_) enable_variable_viscosity(variable_mu0_, variable_options_);
}

void SlabNavierStokes::enable_variable_viscosity(double mu0, KrylovOptions options) {
  variable_mu0_ = mu0;
  variable_options_ = options;
  variable_.reset();  // (the old solver's memory first)
  // Planning::estimate as NavierStokes's, so that its plans are the whole grid's.
  variable_ = std::make_unique<VariableViscositySolver>(grid_, re_ / dt_, beta_, mu0, options, comm_, threads_,
                                                        Planning::estimate, base_);
  scratch_ = slab_vector(grid_, stokes_.slab());
}

KrylovReport SlabNavierStokes::step(const StaggeredVector& f, const ViscosityField& mu) {
  if (!variable_)
    throw UnsupportedError("SlabNavierStokes: call enable_variable_viscosity before a variable-viscosity step");
  build_rhs(f);
  const Slab& s = stokes_.slab();
  if (s.nj > 0) {
    // The explicit part: (1 - beta) Lap u^n replaced by (1 - beta) Div[mu (Grad u^n + Grad u^n^T)],
    // on the rows this rank computes, as NavierStokes::step does on every level.
    const double explicit_part = 1.0 - beta_;
    const LevelSpan span = LevelSpan::slab(grid_, s, halo_[0]->first());
    const std::array<const double*, 3> u{ghosted_[0].data(), ghosted_[1].data(), ghosted_[2].data()};
    const std::array<double*, 3> out{scratch_.x.data(), scratch_.y.data(), scratch_.z.data()};
    StaggeredVector& rhs = adv_prev_;  // build_rhs wrote the rhs over N^{n-1}
    // rhs += c scratch_ on those rows (c = -+explicit_part: r + (-x) is r - x, bit for bit).
    auto update = [&](double c) {
      const std::size_t plane = grid_.plane();
      const std::size_t cells = plane * static_cast<std::size_t>(span.cells.end - span.cells.begin);
      const std::size_t faces = plane * static_cast<std::size_t>(span.faces.end - span.faces.begin);
      for (auto [r, l, n] : {std::tuple{&rhs.x, &scratch_.x, cells}, {&rhs.y, &scratch_.y, faces}, {&rhs.z, &scratch_.z, cells}})
        for (std::size_t q = 0; q < n; ++q) (*r)[q] += c * (*l)[q];
    };
    laplacian_levels(grid_, u, span.first, base_.u_bottom(grid_.ly), base_.u_top(grid_.ly), out, span.out_first,
                     span.cells, span.faces);
    update(-explicit_part);
    viscous_stress_divergence(grid_, mu, u, base_.u_bottom(grid_.ly), base_.u_top(grid_.ly), out, span);
    update(explicit_part);
  }
  const KrylovReport rep = variable_->solve(mu, adv_prev_, flow_);
  finish_step();
  return rep;
}

void SlabNavierStokes::build_rhs(const StaggeredVector& f) {
  const Slab& s = stokes_.slab();
  const double start = MPI_Wtime();
  halo_[0]->fill(flow_.u.x, ghosted_[0]);
  halo_[1]->fill(flow_.u.y, ghosted_[1]);
  halo_[2]->fill(flow_.u.z, ghosted_[2]);
  halo_seconds_ += MPI_Wtime() - start;
  if (s.nj > 0) {
    MomentumRhs m{re_, dt_, beta_, has_prev_, base_};
    m.velocity = {ghosted_[0].data(), ghosted_[1].data(), ghosted_[2].data()};
    m.velocity_first = halo_[0]->first();  // the same for the three (cell levels and the faces below them)
    m.force = {f.x.data(), f.y.data(), f.z.data()};
    m.advection = {adv_.x.data(), adv_.y.data(), adv_.z.data()};
    m.rhs = {adv_prev_.x.data(), adv_prev_.y.data(), adv_prev_.z.data()};
    m.out_first = s.j0;
    m.first_level = s.j0;
    // This rank's cells and the y-faces below them; the rank at the top also the top wall's face.
    m.last_level = s.holds_top_wall(grid_) ? grid_.ny : s.j0 + s.nj - 1;
    m.threads = stokes_.threads();
    momentum_rhs(grid_, m);
  }
}

void SlabNavierStokes::step(const StaggeredVector& f) {
  const Slab& s = stokes_.slab();
  build_rhs(f);
  stokes_.solve_perturbation(adv_prev_, flow_.u, flow_.p);  // adv_prev_ holds the rhs now
  for (int l = 0; l < s.nj; ++l) {
    const double y = base_.walls(grid_.y(Location::x_face, s.j0 + l));
    double* u = flow_.u.x.data() + static_cast<std::size_t>(l) * grid_.plane();
    for (std::size_t q = 0; q < grid_.plane(); ++q) u[q] += y;
  }
  finish_step();
}

void SlabNavierStokes::finish_step() {
  std::swap(adv_prev_, adv_);  // N^n becomes N^{n-1}; the spent rhs buffer takes the next N
  has_prev_ = true;
  t_ += dt_;
  ++steps_;
}

}  // namespace capsflow::fluid
