// Pair-trajectory classification (analysis/trajectory.hpp) on synthetic
// trajectories with a known outcome. Catches: a wrong outcome for each of
// crossing, reversing, rotation, collision and undetermined; a shift of the
// wrong sign or size; a periodic unwrap that leaves jumps (or invents them);
// a min gap that ignores the measured gap or the equivalent radii.
#include "capsflow/analysis/trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

using namespace capsflow;
using analysis::PairOutcome;

namespace {

// Relative trajectory (dx(t), dy(t)) for t in [0, t_end], 401 samples, with capsule 1 at
// minus half of it (the paper's symmetric set-up).
analysis::RelativeTrajectory make(const std::function<double(double)>& dx, const std::function<double(double)>& dy,
                                  double t_end, double L = 1000.0) {
  std::vector<double> t;
  std::vector<Vec3> c0, c1;
  for (int i = 0; i <= 400; ++i) {
    const double ti = t_end * i / 400.0;
    t.push_back(ti);
    c0.push_back({0.5 * dx(ti), 0.5 * dy(ti), 0.0});
    c1.push_back({-0.5 * dx(ti), -0.5 * dy(ti), 0.0});
  }
  return analysis::relative_trajectory(t, c0, c1, L, L);
}

analysis::PairResult classify(const analysis::RelativeTrajectory& r) { return analysis::classify_pair(r, {}); }

}  // namespace

TEST(Trajectory, CrossingWithShift) {
  // Passing over each other: dx from -10 to +10, dy from 1 to 1.4 (shift +0.4).
  const auto r = make([](double t) { return -10 + t; }, [](double t) { return 1 + 0.2 * (1 + std::tanh((t - 10) / 2)); }, 20);
  const auto p = classify(r);
  EXPECT_EQ(p.outcome, PairOutcome::crossing) << p.reason;
  EXPECT_NEAR(p.initial_offset, 1 + 0.2 * (1 + std::tanh(-5.0)), 1e-12);
  EXPECT_NEAR(p.shift, 0.4, 2e-4);
  // min gap from the centroid distance minus two radii (no gap measured).
  double closest = 1e300;
  for (std::size_t i = 0; i < r.t.size(); ++i) closest = std::min(closest, std::hypot(r.dx[i], r.dy[i]));
  EXPECT_NEAR(p.min_gap, closest - 2.0, 1e-12);
  EXPECT_LT(closest, 1.2);
}

TEST(Trajectory, Reversing) {
  // Approach to dx = -2, dy swings from +1 to -1, then back to dx = -10.
  const auto r = make([](double t) { return -2 - 8 * std::pow((t - 10) / 10, 2); },
                      [](double t) { return std::cos(std::numbers::pi * t / 20); }, 20);
  const auto p = classify(r);
  EXPECT_EQ(p.outcome, PairOutcome::reversing) << p.reason;
  EXPECT_NEAR(p.initial_offset, 1.0, 1e-12);
  EXPECT_NEAR(p.final_offset, 1.0, 1e-9);
}

TEST(Trajectory, IncompleteReversalThenCrossingIsCrossing) {
  // Near y0c (Ly = 5a): dy dips below zero while the pair approaches, recovers, and then the pair
  // passes (dx from -10 to +9) with dy back at its initial sign. Catches a classifier that calls
  // every double sign change an orbit in progress (undetermined stops the bisection).
  const auto r = make([](double t) { return t < 10 ? -10 + 0.7 * t : -3 + 1.2 * (t - 10); },
                      [](double t) { return 0.7 - 0.8 * std::exp(-std::pow((t - 8) / 3, 2)) + 0.5 * std::exp(-std::pow((t - 12.5) / 2, 2)); },
                      20);
  const auto p = classify(r);
  EXPECT_EQ(p.outcome, PairOutcome::crossing) << p.reason;
  // The same path stopped before it separates, or ending with dy reversed, stays undetermined.
  const auto half = make([](double t) { return -10 + t; }, [](double t) { return 0.7 * std::cos(std::numbers::pi * t / 20); }, 20);
  EXPECT_EQ(classify(half).outcome, PairOutcome::undetermined) << classify(half).reason;
}

TEST(Trajectory, Rotation) {
  // Orbiting at distance 2.5, clockwise as the shear turns them, through 8 rad.
  const auto r = make([](double t) { return 2.5 * std::cos(std::numbers::pi - 0.1 - t); },
                      [](double t) { return 2.5 * std::sin(std::numbers::pi - 0.1 - t); }, 8);
  const auto p = classify(r);
  EXPECT_EQ(p.outcome, PairOutcome::rotation) << p.reason;
  EXPECT_NEAR(p.turning, -8.0, 1e-9);
}

TEST(Trajectory, HeadOnCollision) {
  // Approaching along the flow with dy -> 0 and stopping 2.02 apart (gap 0.02 a).
  const auto r = make([](double t) { return -2.02 - 1.98 * std::exp(-t); }, [](double t) { return 0.05 * std::exp(-t); }, 10);
  const auto p = classify(r);
  EXPECT_EQ(p.outcome, PairOutcome::collision) << p.reason;
  EXPECT_NEAR(p.min_gap, 0.02, 1e-3);
}

TEST(Trajectory, UndeterminedBeforeTheEncounter) {
  const auto r = make([](double t) { return -10 + t; }, [](double) { return 1.0; }, 4);
  EXPECT_EQ(classify(r).outcome, PairOutcome::undetermined);
}

TEST(Trajectory, CrossingNotYetSeparatedIsProvisional) {
  const auto r = make([](double t) { return -10 + t; }, [](double) { return 1.0; }, 11);
  const auto p = classify(r);
  EXPECT_EQ(p.outcome, PairOutcome::crossing);
  EXPECT_NE(p.reason.find("provisional"), std::string::npos);
}

TEST(Trajectory, UnwrapPeriodicX) {
  // Wrapped at L = 20: 8, 9.5, -9, -7.5 is 8, 9.5, 11, 12.5; a continuous series is unchanged.
  const auto u = analysis::unwrap_periodic({8.0, 9.5, -9.0, -7.5, 9.0}, 20.0);
  EXPECT_DOUBLE_EQ(u[2], 11.0);
  EXPECT_DOUBLE_EQ(u[3], 12.5);
  EXPECT_DOUBLE_EQ(u[4], 9.0);  // -7.5 -> 9: a jump back through the boundary
  const std::vector<double> smooth{-3.0, -1.0, 2.0, 6.0, 9.9, 13.0};
  EXPECT_EQ(analysis::unwrap_periodic(smooth, 20.0), smooth);
}

TEST(Trajectory, WrappedCentroidsGiveTheSameClassification) {
  // The crossing pair in a box Lx = 20 with capsule 0's x wrapped into [-10, 10).
  const double L = 20;
  std::vector<double> t;
  std::vector<Vec3> c0, c1, w0;
  for (int i = 0; i <= 400; ++i) {
    const double ti = 30.0 * i / 400.0;
    t.push_back(ti);
    c0.push_back({-5 + 0.7 * ti, 0.5, 0.0});
    c1.push_back({5 - 0.7 * ti, -0.5, 0.0});
    w0.push_back({c0.back().x - L * std::floor((c0.back().x + L / 2) / L), 0.5, 0.0});
  }
  const auto a = analysis::relative_trajectory(t, c0, c1, L, L);
  const auto b = analysis::relative_trajectory(t, w0, c1, L, L);
  for (std::size_t i = 0; i < t.size(); ++i) ASSERT_NEAR(a.dx[i], b.dx[i], 1e-9) << i;
  EXPECT_EQ(analysis::classify_pair(b, {}).outcome, PairOutcome::crossing);
}

TEST(Trajectory, MeasuredGapIsPreferred) {
  const auto r = make([](double t) { return -10 + t; }, [](double) { return 2.5; }, 20);
  analysis::GapSource g;
  g.gap = std::vector<double>(r.t.size(), std::nan(""));
  (*g.gap)[200] = 0.37;  // measured near the closest approach; NaN elsewhere
  EXPECT_NEAR(analysis::classify_pair(r, g).min_gap, 0.37, 1e-12);
  g.gap.reset();
  g.radii = 1.8;  // smaller equivalent radii: a larger centroid-based gap
  EXPECT_NEAR(analysis::classify_pair(r, g).min_gap, 2.5 - 1.8, 1e-9);
}
