#pragma once
// Coupled red-cell runs and their classification as tumbling or swinging, shared by
// rbc_motion_test.cpp (label `slow`: lambda != 1) and rbc_regime_test.cpp (the cheap version in
// `make test`). A biconcave Skalak cell (C = 10, kappa_hat = 0.01, 1280 elements) started at
// theta0 = pi/4 in Stokes flow; the shear u = (y, 0, 0) turns the cell clockwise (theta decreasing).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "capsflow/config/loader.hpp"
#include "capsflow/sim/simulation.hpp"

namespace capsflow::test {

// theta(t), unwrapped across the jumps of pi that its range (-pi/2, pi/2] makes.
struct Series {
  std::vector<double> t, theta;
};

// The cell at (G, lambda) to t_end, theta sampled every 10 steps. Coarse: 24 x 18 x 18 cells of
// a/3 in an 8a x 6a x 6a box, one thread.
inline Series run_cell(double G, double lambda, double t_end) {
  using std::numbers::pi;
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

inline void print(const char* name, const Series& s) {
  std::printf("%s: theta(t) [rad]:", name);
  for (std::size_t i = 0; i < s.t.size(); i += std::max<std::size_t>(1, s.t.size() / 12))
    std::printf(" (%.1f, %.3f)", s.t[i], s.theta[i]);
  std::printf(" (%.1f, %.3f)\n", s.t.back(), s.theta.back());
}

// Tumbling: the unwrapped theta passes -pi/2 and never turns back (0.02 rad of noise allowed).
inline void expect_tumbling(const Series& s) {
  EXPECT_LT(s.theta.back(), -std::numbers::pi / 2) << "unwrapped theta has passed -pi/2";
  for (std::size_t i = 1; i < s.theta.size(); ++i) EXPECT_LE(s.theta[i], s.theta[i - 1] + 0.02) << "t = " << s.t[i];
}

// Swinging: after `settle`, theta stays in (0, pi/2) and turns back up from its lowest value by at
// least 0.05 rad (a swing, not a slow tumble).
inline void expect_swinging(const Series& s, double settle) {
  double lowest = std::numbers::pi;
  for (std::size_t i = 0; i < s.t.size(); ++i)
    if (s.t[i] > settle) {
      EXPECT_GT(s.theta[i], 0.0) << "t = " << s.t[i];
      EXPECT_LT(s.theta[i], std::numbers::pi / 2) << "t = " << s.t[i];
      lowest = std::min(lowest, s.theta[i]);
    }
  EXPECT_GT(s.theta.back(), lowest + 0.05) << "theta turns back up: a swing, not a slow tumble";
}

// Runs the cell at (G, lambda) to t = 10 and expects the regime (swinging: settled after t = 3).
inline void expect_regime(double G, double lambda, bool tumbling) {
  const Series s = run_cell(G, lambda, 10.0);
  const std::string name = fmt::format("{} (G = {}, lambda = {})", tumbling ? "tumbling" : "swinging", G, lambda);
  print(name.c_str(), s);
  if (tumbling) expect_tumbling(s);
  else expect_swinging(s, 3.0);
}

}  // namespace capsflow::test
