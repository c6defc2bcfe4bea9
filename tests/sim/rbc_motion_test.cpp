// Coupled red-cell runs at a clearly tumbling and a clearly swinging setting
// (label `slow`; docs/rbc.md). Coarse: 24 x 18 x 18 cells of a/3 in an
// 8a x 6a x 6a box, a 1280-element biconcave Skalak cell (C = 10,
// kappa_hat = 0.01) started at theta0 = pi/4. Catches a cell that cannot
// tumble (a membrane too soft, a viscosity ratio with no effect) or cannot
// swing (a reference state that is not the initial shape, a wrong
// inclination), and the wrong sense of rotation (the shear u = (y, 0, 0)
// turns the cell clockwise, theta decreasing).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "capsflow/config/loader.hpp"
#include "capsflow/sim/simulation.hpp"

using namespace capsflow;
using std::numbers::pi;

namespace {

// theta(t), unwrapped across the jumps of pi that its range (-pi/2, pi/2] makes.
struct Series {
  std::vector<double> t, theta;
};

Series run_cell(double G, double lambda, double t_end) {
  const std::vector<std::string> o{"domain.size=[8.0, 6.0, 6.0]", "grid.cells=[24, 18, 18]",
                                   "time.t_end=" + std::to_string(t_end), "capsule[0].shape=biconcave",
                                   "capsule[0].level=3", "capsule[0].law=skalak", "capsule[0].area_dilation=10",
                                   "capsule[0].bending=0.01", "capsule[0].G=" + std::to_string(G),
                                   "capsule[0].viscosity_ratio=" + std::to_string(lambda),
                                   "capsule[0].inclination=" + std::to_string(pi / 4)};
  sim::Simulation s(config::build(config::builtin_default(o)), 1);
  Series out;
  double previous = s.capsule_rows()[0].shape.theta, offset = 0;
  out.t.push_back(0);
  out.theta.push_back(previous);
  while (s.steps() < s.total_steps()) {
    s.step();
    if (s.steps() % 10 != 0 && s.steps() != s.total_steps()) continue;
    const double theta = s.capsule_rows()[0].shape.theta;
    if (theta - previous > pi / 2) offset -= pi;  // wrapped from -pi/2 to +pi/2: the cell kept turning clockwise
    if (theta - previous < -pi / 2) offset += pi;
    previous = theta;
    out.t.push_back(s.time());
    out.theta.push_back(theta + offset);
  }
  return out;
}

void print(const char* name, const Series& s) {
  std::printf("%s: theta(t) [rad]:", name);
  for (std::size_t i = 0; i < s.t.size(); i += std::max<std::size_t>(1, s.t.size() / 12))
    std::printf(" (%.1f, %.3f)", s.t[i], s.theta[i]);
  std::printf(" (%.1f, %.3f)\n", s.t.back(), s.theta.back());
}

}  // namespace

TEST(RedCellMotion, TumblesAtLowShearAndHighViscosityRatio) {
  // G = 0.05, lambda = 5: the membrane is too stiff and the inside too viscous to tank-tread
  // (paper Fig. 10: tumbling at low G, high lambda). The disc turns over like a rigid body.
  // Measured: theta = 0.11 at t = 3.3, -0.62 at 6.7, -1.43 at 7.8, -2.66 at t = 10.
  const Series s = run_cell(0.05, 5.0, 10.0);
  print("tumbling (G = 0.05, lambda = 5)", s);
  EXPECT_LT(s.theta.back(), -pi / 2) << "unwrapped theta has passed -pi/2";
  for (std::size_t i = 1; i < s.theta.size(); ++i) EXPECT_LE(s.theta[i], s.theta[i - 1] + 0.02) << "t = " << s.t[i];
}

TEST(RedCellMotion, SwingsAtHighShearAndLowViscosityRatio) {
  // G = 0.5, lambda = 0.5: the membrane tank-treads and theta settles to oscillate about a
  // positive mean (paper Fig. 10: swinging at high G, low lambda).
  // Measured: theta falls from pi/4 to 0.246 at t = 5, then rises again to 0.41 at t = 10.
  const Series s = run_cell(0.5, 0.5, 10.0);
  print("swinging (G = 0.5, lambda = 0.5)", s);
  double lowest = pi;
  for (std::size_t i = 0; i < s.t.size(); ++i)
    if (s.t[i] > 3.0) {
      EXPECT_GT(s.theta[i], 0.0) << "t = " << s.t[i];
      EXPECT_LT(s.theta[i], pi / 2) << "t = " << s.t[i];
      lowest = std::min(lowest, s.theta[i]);
    }
  EXPECT_GT(s.theta.back(), lowest + 0.05) << "theta turns back up: a swing, not a slow tumble";
}
