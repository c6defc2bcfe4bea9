// Diffusion analysis on synthetic trajectories with known answers. Catches:
// a variance that keeps the mean drift (eq. 4.1 subtracts it), a wrong
// reference time, exponents off for ballistic, diffusive and confined
// motion, D off by the factor 2 of sigma^2 = 2 D t, intervals that do not
// cover the truth, and unwrapping that breaks or alters trajectories.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "capsflow/analysis/diffusion.hpp"

using namespace capsflow;
using namespace capsflow::analysis;

namespace {

// Standard normal numbers by Box-Muller on our own uniforms (portable).
class Normal {
 public:
  explicit Normal(std::uint64_t seed) : rng_(seed) {}
  double operator()() {
    const double u1 = (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53, u2 = static_cast<double>(rng_() >> 11) * 0x1.0p-53;
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * 3.141592653589793 * u2);
  }

 private:
  std::mt19937_64 rng_;
};

// n walkers, steps of dt, Gaussian increments of variance 2 D dt per direction;
// `wall`: reflect y into [-wall, wall] (0: free).
Trajectories random_walk(int n, int steps, double dt, double D, std::uint64_t seed, double wall = 0) {
  Normal g(seed);
  Trajectories tr;
  std::vector<Vec3> x(static_cast<std::size_t>(n));
  const double s = std::sqrt(2 * D * dt);
  for (int k = 0; k <= steps; ++k) {
    tr.t.push_back(k * dt);
    tr.x.push_back(x);
    for (auto& p : x) {
      p += s * Vec3{g(), g(), g()};
      if (wall > 0) {
        if (p.y > wall) p.y = 2 * wall - p.y;
        if (p.y < -wall) p.y = -2 * wall - p.y;
      }
    }
  }
  return tr;
}

}  // namespace

TEST(Diffusion, RandomWalkGivesAlphaOneAndItsD) {
  const double D = 0.05;
  const auto tr = random_walk(200, 400, 1.0, D, 42);
  DiffusionOptions opt;
  opt.t_ref = 0;
  opt.window_lo = 10;
  opt.window_hi = 400;
  opt.bootstrap = 400;
  const auto r = analyse_diffusion(tr, opt);
  for (const DirectionResult* d : {&r.x, &r.y, &r.z}) {
    EXPECT_NEAR(d->alpha.value, 1.0, 0.1);
    // Within twice the interval's half width of the truth, and the interval covers it.
    const double half = 0.5 * (d->D.hi - d->D.lo);
    EXPECT_GT(half, 0.0);
    EXPECT_LT(half, 0.3 * D);  // 200 walkers: about 10 % statistical error
    EXPECT_NEAR(d->D.value, D, 2 * half);
    EXPECT_LE(d->D.lo, D);
    EXPECT_GE(d->D.hi, D);
  }
}

TEST(Diffusion, BallisticMotionGivesAlphaTwo) {
  // x_c = v_c t: sigma^2 = var(v) lag^2 exactly, whatever the reference time.
  Normal g(3);
  Trajectories tr;
  std::vector<Vec3> v(50);
  for (auto& u : v) u = {g(), g(), g()};
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.1 * k;
    tr.t.push_back(t);
    std::vector<Vec3> x;
    for (const auto& u : v) x.push_back(t * u + Vec3{5.0, 1.0, -2.0});
    tr.x.push_back(x);
  }
  DiffusionOptions opt;
  opt.t_ref = 2.0;
  opt.window_lo = 1;
  opt.window_hi = 18;
  opt.bootstrap = 50;
  const auto r = analyse_diffusion(tr, opt);
  EXPECT_DOUBLE_EQ(r.t_ref, 2.0);
  EXPECT_NEAR(r.series.lag.back(), 18.0, 1e-12);
  EXPECT_NEAR(r.x.alpha.value, 2.0, 1e-9);
  EXPECT_NEAR(r.z.alpha.value, 2.0, 1e-9);
}

TEST(Diffusion, ConfinedWalkSaturates) {
  // Reflected in |y| <= 1: sigma_y^2 levels off (alpha -> 0) while x stays diffusive.
  const auto tr = random_walk(200, 2000, 1.0, 0.05, 9, 1.0);
  DiffusionOptions opt;
  opt.t_ref = 0;
  opt.window_lo = 500;
  opt.window_hi = 2000;
  opt.bootstrap = 50;
  const auto r = analyse_diffusion(tr, opt);
  EXPECT_LT(std::abs(r.y.alpha.value), 0.1);
  EXPECT_NEAR(r.x.alpha.value, 1.0, 0.15);
  // The plateau of a uniform distribution on [-1, 1] against a fixed start: 1/3 + <y0^2> = 1/3.
  EXPECT_NEAR(r.series.sigma2.back().y, 1.0 / 3.0, 0.1);
}

TEST(Diffusion, TheMeanDriftIsRemoved) {
  // Eq. 4.1 is a variance: a common drift of every capsule changes nothing.
  auto tr = random_walk(30, 50, 1.0, 0.1, 5);
  auto drifted = tr;
  for (std::size_t k = 0; k < tr.t.size(); ++k)
    for (auto& p : drifted.x[k]) p += Vec3{3.0 * tr.t[k], -0.5 * tr.t[k], 0.0};
  const auto a = displacement_variance(tr, 0), b = displacement_variance(drifted, 0);
  for (std::size_t k = 0; k < a.t.size(); ++k) {
    EXPECT_NEAR(a.sigma2[k].x, b.sigma2[k].x, 1e-9);
    EXPECT_NEAR(a.sigma2[k].y, b.sigma2[k].y, 1e-9);
  }
}

TEST(Diffusion, UnwrappingRestoresTrajectoriesThatCrossedTheBoundaries) {
  const double Lx = 4, Lz = 3;
  // Steps of 0.2 a (rms), far below L/2, over 1000 outputs: several boxes travelled.
  const auto original = random_walk(20, 1000, 1.0, 0.02, 17);
  auto wrapped = original;
  for (auto& row : wrapped.x)
    for (auto& p : row) {
      p.x -= Lx * std::floor(p.x / Lx + 0.5);
      p.z -= Lz * std::floor(p.z / Lz + 0.5);
    }
  auto unwrapped = wrapped;
  unwrap_periodic(unwrapped, Lx, Lz);
  double moved = 0;
  for (std::size_t k = 0; k < original.t.size(); ++k)
    for (std::size_t c = 0; c < 20; ++c) {
      EXPECT_NEAR(unwrapped.x[k][c].x, original.x[k][c].x, 1e-9);
      EXPECT_NEAR(unwrapped.x[k][c].z, original.x[k][c].z, 1e-9);
      moved = std::max(moved, std::abs(original.x[k][c].x));
    }
  EXPECT_GT(moved, Lx);  // the test did cross boundaries
  auto again = original;  // continuous input is left alone
  unwrap_periodic(again, Lx, Lz);
  EXPECT_EQ(again.x.back()[3].x, original.x.back()[3].x);
}

TEST(Diffusion, AWindowBeyondTheRunFallsBackToTheLastDecade) {
  const auto tr = random_walk(10, 100, 0.5, 0.1, 2);
  DiffusionOptions opt;  // the paper's [100, 1000] on a run that ends at 50
  opt.bootstrap = 10;
  const auto r = analyse_diffusion(tr, opt);
  EXPECT_FALSE(r.window_note.empty());
  EXPECT_NEAR(r.window_hi, 40.0, 1e-9);  // lags from t_ref = 10
  EXPECT_NEAR(r.window_lo, 4.0, 1e-9);
}
