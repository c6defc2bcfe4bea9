#include "capsflow/fluid/diagnostics.hpp"

#include <cstdio>
#include <string>

#include "capsflow/core/error.hpp"
#include "capsflow/fluid/operators.hpp"

namespace capsflow::fluid {
namespace {

// sum over the plane at level j of f(a[q]).
template <class F>
std::vector<double> sums_per_level(const Grid& g, const RealArray& a, int levels, F f) {
  std::vector<double> s(levels, 0.0);
#pragma omp parallel for schedule(static) if (g.plane() * static_cast<std::size_t>(levels) >= 32768)
  for (int j = 0; j < levels; ++j) {
    const double* p = a.data() + g.index(j, 0, 0);
    double t = 0;
    for (std::size_t q = 0; q < g.plane(); ++q) t += f(p[q]);
    s[j] = t;
  }
  return s;
}

double total(const std::vector<double>& s) {
  double t = 0;
  for (double v : s) t += v;
  return t;
}

double plane_mean(const Grid& g, const RealArray& a, int j) {
  const double* p = a.data() + g.index(j, 0, 0);
  double t = 0;
  for (std::size_t q = 0; q < g.plane(); ++q) t += p[q];
  return t / static_cast<double>(g.plane());
}

}  // namespace

double kinetic_energy(const Grid& g, const StaggeredVector& u) {
  auto sq = [](double v) { return v * v; };
  const double s = total(sums_per_level(g, u.x, g.ny, sq)) + total(sums_per_level(g, u.y, g.ny + 1, sq)) +
                   total(sums_per_level(g, u.z, g.ny, sq));
  return 0.5 * s * g.hx * g.hy * g.hz;
}

double wall_shear_bottom(const Grid& g, const StaggeredVector& u, const BaseFlow& base, double mu_wall) {
  return mu_wall * 2 * (plane_mean(g, u.x, 0) - base.u_bottom(g.ly)) / g.hy;
}

double wall_shear_top(const Grid& g, const StaggeredVector& u, const BaseFlow& base, double mu_wall) {
  return mu_wall * 2 * (base.u_top(g.ly) - plane_mean(g, u.x, g.ny - 1)) / g.hy;
}

// Per level, then the levels in order (the order sums_per_level and total give); no allocation, so
// the flow-rate control (flow_rate_control.cpp) calls it in the step.
double flow_rate(const Grid& g, const StaggeredVector& u) {
  double s = 0;
  for (int j = 0; j < g.ny; ++j) {
    const double* p = u.x.data() + g.index(j, 0, 0);
    double t = 0;
    for (std::size_t q = 0; q < g.plane(); ++q) t += p[q];
    s += t;
  }
  return s / static_cast<double>(g.plane()) * g.hy;
}

LevelSums level_sums(const Grid& g, const StaggeredVector& u, int centre_levels, int face_levels) {
  auto sq = [](double v) { return v * v; };
  auto same = [](double v) { return v; };
  return {sums_per_level(g, u.x, centre_levels, same), sums_per_level(g, u.x, centre_levels, sq),
          sums_per_level(g, u.y, face_levels, sq), sums_per_level(g, u.z, centre_levels, sq)};
}

// The same expressions as kinetic_energy, wall_shear_* (mu_wall = 1) and flow_rate, from the sums:
// a level's sum is plane_mean's times the plane, and the levels are added in order, so the values
// are bitwise theirs.
FluidDiagnostics diagnose_from(const Grid& g, const LevelSums& s, double max_divergence, const BaseFlow& base, double t) {
  const double plane = static_cast<double>(g.plane());
  FluidDiagnostics d;
  d.t = t;
  d.kinetic_energy = 0.5 * (total(s.u2) + total(s.v2) + total(s.w2)) * g.hx * g.hy * g.hz;
  d.wall_shear_top = 1.0 * 2 * (base.u_top(g.ly) - s.u.back() / plane) / g.hy;
  d.wall_shear_bottom = 1.0 * 2 * (s.u.front() / plane - base.u_bottom(g.ly)) / g.hy;
  d.flow_rate = total(s.u) / plane * g.hy;
  d.max_divergence = max_divergence;
  d.pressure_gradient = base.drive;
  return d;
}

FluidDiagnostics diagnose(const Grid& g, const FlowField& f, const BaseFlow& base, double t) {
  return diagnose_from(g, level_sums(g, f.u, g.ny, g.ny + 1), max_abs_divergence(g, f.u), base, t);
}

std::string fluid_csv_header() {
  return "t,kinetic_energy,wall_shear_top,wall_shear_bottom,flow_rate,max_divergence,pressure_gradient";
}

std::string fluid_csv_row(const FluidDiagnostics& d) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", d.t, d.kinetic_energy, d.wall_shear_top,
                d.wall_shear_bottom, d.flow_rate, d.max_divergence, d.pressure_gradient);
  return buf;
}

Slice slice_xy(const Grid& g, const RealArray& field, Location l, int k) {
  if (k < 0 || k >= g.nz) throw ConfigError("slice_xy: z-index " + std::to_string(k) + " outside the grid");
  Slice s;
  s.n_a = g.levels(l);
  s.n_b = g.nx;
  for (int j = 0; j < s.n_a; ++j) s.coord_a.push_back(g.y(l, j));
  for (int i = 0; i < s.n_b; ++i) s.coord_b.push_back(g.x(l, i));
  s.values.resize(static_cast<std::size_t>(s.n_a) * s.n_b);
  for (int j = 0; j < s.n_a; ++j)
    for (int i = 0; i < s.n_b; ++i) s.values[static_cast<std::size_t>(j) * s.n_b + i] = field[g.index(j, i, k)];
  return s;
}

Slice slice_xz(const Grid& g, const RealArray& field, Location l, int j) {
  if (j < 0 || j >= g.levels(l)) throw ConfigError("slice_xz: y-level " + std::to_string(j) + " outside the grid");
  Slice s;
  s.n_a = g.nx;
  s.n_b = g.nz;
  for (int i = 0; i < s.n_a; ++i) s.coord_a.push_back(g.x(l, i));
  for (int k = 0; k < s.n_b; ++k) s.coord_b.push_back(g.z(l, k));
  s.values.assign(field.begin() + static_cast<std::ptrdiff_t>(g.index(j, 0, 0)),
                  field.begin() + static_cast<std::ptrdiff_t>(g.index(j, 0, 0) + g.plane()));
  return s;
}

}  // namespace capsflow::fluid
