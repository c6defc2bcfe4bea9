#include "capsflow/fluid/base_flow.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "capsflow/core/error.hpp"

namespace capsflow::fluid {

BaseFlow BaseFlow::shear() { return BaseFlow{}; }

BaseFlow BaseFlow::poiseuille(double ly) {
  if (!(ly > 0)) throw ConfigError("poiseuille base flow: the channel height must be positive");
  return BaseFlow{BaseFlowKind::poiseuille, 0.0, 0.0, 2.0 / ly};
}

BaseFlow BaseFlow::couette_poiseuille(double ly, double u_bottom, double u_top, double drive) {
  if (!(ly > 0)) throw ConfigError("couette_poiseuille base flow: the channel height must be positive");
  if (!std::isfinite(u_bottom) || !std::isfinite(u_top) || !std::isfinite(drive))
    throw ConfigError("couette_poiseuille base flow: wall speeds and pressure gradient must be finite");
  return BaseFlow{BaseFlowKind::couette_poiseuille, 0.5 * (u_top + u_bottom), (u_top - u_bottom) / ly, drive};
}

double BaseFlow::laminar(double ly, double y) const {
  if (drive == 0) return walls(y);
  return walls(y) + 0.5 * drive * (0.25 * ly * ly - y * y);
}

// The parabola shifted by G hy^2/8 meets the ghost condition of the walls exactly (base_flow.hpp).
double BaseFlow::laminar_on_grid(const Grid& g, double y) const {
  if (drive == 0) return walls(y);
  return walls(y) + 0.5 * drive * (0.25 * g.ly * g.ly + 0.25 * g.hy * g.hy - y * y);
}

double BaseFlow::max_speed(double ly) const {
  double m = std::max(std::abs(u_bottom(ly)), std::abs(u_top(ly)));
  if (drive != 0) {
    const double y_star = std::clamp(wall_shear / drive, -0.5 * ly, 0.5 * ly);  // du0/dy = 0
    m = std::max(m, std::abs(laminar(ly, y_star)));
  }
  return m;
}

double BaseFlow::laminar_flow_rate(const Grid& g) const {
  double q = 0;
  for (int j = 0; j < g.ny; ++j) q += laminar_on_grid(g, g.y(Location::x_face, j));
  return q * g.hy;
}

std::string BaseFlow::describe(double ly) const {
  switch (kind) {
    case BaseFlowKind::shear:
      return fmt::format("shear flow u = y (walls at {:g} and {:g})", u_bottom(ly), u_top(ly));
    case BaseFlowKind::poiseuille:
      return fmt::format("plane Poiseuille flow, walls at rest, -dp/dx = {:g} (wall shear rate 1, centre-line speed {:g})",
                         drive, laminar(ly, 0.0));
    case BaseFlowKind::couette_poiseuille:
      return fmt::format("Couette-Poiseuille flow, walls at {:g} and {:g}, -dp/dx = {:g}", u_bottom(ly), u_top(ly), drive);
  }
  return {};
}

namespace {

template <class Profile>
void set_profile(const Grid& g, FlowField& f, Profile u_of_y) {
  for (int j = 0; j < g.ny; ++j) {
    const double u = u_of_y(g.y(Location::x_face, j));
    std::fill_n(f.u.x.begin() + static_cast<std::ptrdiff_t>(g.index(j, 0, 0)), g.plane(), u);
  }
  std::fill(f.u.y.begin(), f.u.y.end(), 0.0);
  std::fill(f.u.z.begin(), f.u.z.end(), 0.0);
  std::fill(f.p.begin(), f.p.end(), 0.0);
}

}  // namespace

void set_laminar(const Grid& g, const BaseFlow& base, FlowField& f) {
  set_profile(g, f, [&](double y) { return base.laminar_on_grid(g, y); });
}

void set_walls(const Grid& g, const BaseFlow& base, FlowField& f) {
  set_profile(g, f, [&](double y) { return base.walls(y); });
}

void set_drive(const BaseFlow& base, StaggeredVector& f) {
  const std::array<double, 3> g = base.drive_force();
  std::fill(f.x.begin(), f.x.end(), g[0]);
  std::fill(f.y.begin(), f.y.end(), g[1]);
  std::fill(f.z.begin(), f.z.end(), g[2]);
}

}  // namespace capsflow::fluid
