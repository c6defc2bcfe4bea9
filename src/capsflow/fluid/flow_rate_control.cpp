#include "capsflow/fluid/flow_rate_control.hpp"

#include "capsflow/core/error.hpp"
#include "capsflow/fluid/diagnostics.hpp"

namespace capsflow::fluid {

FlowRateControl::FlowRateControl(const Grid& grid, double alpha, double beta)
    : grid_(grid), r_(grid.ny, 0.0), c_(grid.ny, 0.0) {
  set_coefficients(alpha, beta);
}

// (alpha - beta D_yy) r = 1 with D_yy r_j = (r_{j+1} - 2 r_j + r_{j-1})/hy^2 and the ghosts
// r_{-1} = -r_0, r_{Ny} = -r_{Ny-1} (the wall at rest in the perturbation): the Thomas algorithm.
void FlowRateControl::set_coefficients(double alpha, double beta) {
  if (!(alpha >= 0) || !(beta > 0)) throw ConfigError("flow-rate control: needs alpha >= 0 and beta > 0");
  const int n = grid_.ny;
  const double off = -beta / (grid_.hy * grid_.hy);
  const auto diag = [&](int j) { return alpha - off * ((j == 0 || j == n - 1) ? 3.0 : 2.0); };
  double b = diag(0);
  r_[0] = 1.0 / b;
  c_[0] = off / b;
  for (int j = 1; j < n; ++j) {
    b = diag(j) - off * c_[j - 1];
    c_[j] = off / b;
    r_[j] = (1.0 - off * r_[j - 1]) / b;
  }
  for (int j = n - 2; j >= 0; --j) r_[j] -= c_[j] * r_[j + 1];
  q_r_ = 0;
  for (double v : r_) q_r_ += v;
  q_r_ *= grid_.hy;
}

// The flow rate of fluid.csv (diagnostics.hpp), so that it reports the target to round-off.
double FlowRateControl::correct(StaggeredVector& u, double target) const {
  const double dG = drive_change(flow_rate(grid_, u), target);
  add_response(u.x, 0, grid_.ny, dG);
  return dG;
}

void FlowRateControl::add_response(RealArray& ux, int first, int levels, double dG) const {
  const std::size_t plane = grid_.plane();
  for (int j = 0; j < levels; ++j) {
    double* p = ux.data() + static_cast<std::size_t>(j) * plane;
    const double add = dG * r_[static_cast<std::size_t>(first + j)];
    for (std::size_t k = 0; k < plane; ++k) p[k] += add;
  }
}

}  // namespace capsflow::fluid
