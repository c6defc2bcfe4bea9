// Motion classifier on synthetic theta(t) and phase(t) signals with known
// regime and numbers. Catches: a wrong unwrap of the pi jump of a tumbling
// axis, noise counted as swings or as double flips, wrong period / amplitude
// / mean / tank-treading rate, and short or ambiguous series classified with
// false confidence instead of `undetermined`.
#include "capsflow/analysis/motion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>

using namespace capsflow::analysis;

namespace {

constexpr double pi = std::numbers::pi;

// theta wrapped into (-pi/2, pi/2] as the inertia tensor gives it.
double wrapped(double a) {
  a -= pi * std::round(a / pi);
  return a <= -pi / 2 ? a + pi : a;
}

struct Series {
  std::vector<double> t, theta, phase;
};

// Samples an unwrapped inclination and a tank-treading rate psi' (phase =
// theta - psi' t) every dt on [0, t_end], with optional white noise on theta.
Series sample(const std::function<double(double)>& theta, double t_end, double dt = 0.05, double tt_rate = 0.0,
              double noise = 0.0, unsigned seed = 1) {
  Series s;
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const int n = static_cast<int>(std::lround(t_end / dt));
  for (int i = 0; i <= n; ++i) {
    const double t = i * dt;
    const double th = theta(t) + noise * n01(rng);
    s.t.push_back(t);
    s.theta.push_back(wrapped(th));
    s.phase.push_back(th - tt_rate * t);
  }
  return s;
}

MotionResult classify(const Series& s, bool with_phase = true) {
  return classify_motion(s.t, s.theta, with_phase ? s.phase : std::vector<double>{});
}

}  // namespace

// Catches: a tumbling axis' jump from -pi/2 to pi/2 left in (it would look
// like a huge swing), or a swing step mistaken for a jump.
TEST(Motion, UnwrapRemovesPiJumpsOnly) {
  const std::vector<double> raw{0.2, -0.5, -1.4, 1.5, 0.9, 0.95, 0.3};
  const auto u = unwrap_theta(raw);
  ASSERT_EQ(u.size(), raw.size());
  EXPECT_DOUBLE_EQ(u[2], -1.4);
  EXPECT_NEAR(u[3], 1.5 - pi, 1e-12);
  EXPECT_NEAR(u[4], 0.9 - pi, 1e-12);
  EXPECT_NEAR(u[6], 0.3 - pi, 1e-12);
}

// Catches: a noise estimate that ignores the noise or mistakes a smooth
// well-sampled signal for noise.
TEST(Motion, NoiseEstimate) {
  const auto smooth = sample([](double t) { return 0.3 + 0.1 * std::sin(t); }, 50.0);
  EXPECT_LT(noise_estimate(smooth.theta), 1e-3);
  const auto noisy = sample([](double t) { return 0.3 + 0.1 * std::sin(t); }, 50.0, 0.05, 0.0, 0.01);
  EXPECT_NEAR(noise_estimate(noisy.theta), 0.01, 0.002);
}

// Catches: wrong swinging period, amplitude, mean or tank-treading rate.
TEST(Motion, Swinging) {
  const auto s = sample([](double t) { return 0.4 + 0.1 * std::sin(2 * pi * t / 5.0); }, 50.0, 0.05, 0.5);
  const auto r = classify(s);
  EXPECT_EQ(r.regime, MotionRegime::swinging) << r.reason;
  EXPECT_NEAR(r.mean_theta, 0.4, 2e-3);
  EXPECT_NEAR(r.swing_amplitude, 0.1, 1e-3);
  EXPECT_NEAR(r.period, 5.0, 0.05);
  EXPECT_NEAR(r.tank_treading_frequency, 0.5, 1e-3);
  EXPECT_EQ(r.flips, 0);
  EXPECT_NEAR(r.analysed_from, 10.0, 1e-9);  // the default discards the first 20 %
}

// Catches: noise counted as swing reversals (a wrong period) or the swing
// lost under a threshold raised too far.
TEST(Motion, SwingingWithNoise) {
  const auto s = sample([](double t) { return 0.3 + 0.08 * std::sin(2 * pi * t / 6.0); }, 60.0, 0.05, 0.4, 0.004);
  const auto r = classify(s);
  EXPECT_EQ(r.regime, MotionRegime::swinging) << r.reason;
  EXPECT_NEAR(r.period, 6.0, 0.15);
  EXPECT_NEAR(r.swing_amplitude, 0.08, 0.01);
  EXPECT_NEAR(r.mean_theta, 0.3, 0.005);
  EXPECT_NEAR(r.tank_treading_frequency, 0.4, 0.01);
}

// Catches: tumbling not recognised through the wrap, a wrong tumbling period,
// or a tank-treading rate reported for a rigidly rotating cell.
TEST(Motion, Tumbling) {
  const auto s = sample([](double t) { return 0.7 - pi * t / 10.0 + 0.2 * std::sin(2 * pi * t / 10.0); }, 60.0);
  const auto r = classify(s);
  EXPECT_EQ(r.regime, MotionRegime::tumbling) << r.reason;
  EXPECT_NEAR(r.period, 10.0, 0.05);
  EXPECT_NEAR(r.tank_treading_frequency, 0.0, 1e-9);
  EXPECT_GE(r.flips, 4);
  EXPECT_TRUE(std::isnan(r.mean_theta));
}

// Catches: noise about theta = -pi/2 counted as several flips per pass.
TEST(Motion, TumblingWithNoiseCountsEachFlipOnce) {
  const auto s = sample([](double t) { return 1.0 - pi * t / 8.0; }, 80.0, 0.05, 0.0, 0.01, 7);
  const auto r = classify(s);
  EXPECT_EQ(r.regime, MotionRegime::tumbling) << r.reason;
  // Theta falls from 1 - 2 pi (t = 16) to 1 - 10 pi (t = 80): 8 passes of a level -pi/2 - k pi.
  EXPECT_EQ(r.flips, 8);
  EXPECT_NEAR(r.period, 8.0, 0.05);
}

// Catches: a constant inclination (a tank-treading sphere) reported as
// swinging or undetermined; the decaying start-up is discarded.
TEST(Motion, SteadyTankTreading) {
  const auto s = sample([](double t) { return 0.35 + 0.2 * std::exp(-t); }, 30.0, 0.05, 0.3, 0.001);
  const auto r = classify(s);
  EXPECT_EQ(r.regime, MotionRegime::steady) << r.reason;
  EXPECT_NEAR(r.mean_theta, 0.35, 1e-3);
  EXPECT_LT(r.swing_amplitude, 0.01);
  EXPECT_NEAR(r.tank_treading_frequency, 0.3, 1e-3);
}

// Catches: swinging followed by tumbling classified as either alone.
TEST(Motion, TransientSwingingThenTumbling) {
  const auto s = sample(
      [](double t) { return t < 51.25 ? 0.3 + 0.15 * std::sin(2 * pi * t / 5.0) : 0.45 - pi * (t - 51.25) / 8.0; }, 100.0);
  const auto r = classify(s);
  EXPECT_EQ(r.regime, MotionRegime::transient) << r.reason;
  EXPECT_EQ(r.sequence, "swinging -> tumbling");
  EXPECT_NEAR(r.changed_at, 51.25, 0.05);  // the last swing maximum, where the fall begins
  EXPECT_NEAR(r.period, 8.0, 0.05);
  EXPECT_NEAR(r.swing_amplitude, 0.15, 2e-3);
  EXPECT_NEAR(r.mean_theta, 0.3, 5e-3);
}

// Catches: alternating stretches of swinging and tumbling not recognised.
TEST(Motion, Intermittent) {
  // Cycles of 3 swinging periods (5 each, starting and ending at a maximum)
  // and 2 flips (8 each): 31 per cycle, continuous.
  const auto theta = [](double t) {
    const double cycle = 31.0;
    const int k = static_cast<int>(std::floor(t / cycle));
    const double tau = t - k * cycle, base = 0.3 - 2 * pi * k;
    return tau < 15 ? base + 0.12 * std::cos(2 * pi * tau / 5.0) : base + 0.12 - pi * (tau - 15) / 8.0;
  };
  const auto s = sample(theta, 4 * 31.0);
  const auto r = classify(s);
  EXPECT_EQ(r.regime, MotionRegime::intermittent) << r.reason;
  // The analysed part (from 24.8) starts in the first cycle's tumbling, whose last flip is the
  // second crossing of -pi/2 - k pi after t = 15: 15 + (0.42 + pi/2) / (pi/8) + 8 = 28.07.
  EXPECT_EQ(r.sequence, "tumbling <-> swinging");
  EXPECT_NEAR(r.changed_at, 15 + (0.42 + pi / 2) / (pi / 8) + 8, 0.05);
  EXPECT_NEAR(r.period, 8.0, 0.1);
  EXPECT_NEAR(r.swing_amplitude, 0.12, 5e-3);
  EXPECT_NEAR(r.mean_theta, 0.3, 0.01);
}

// Catches: a classification without the phase that invents a tank-treading rate.
TEST(Motion, WithoutPhaseTheFrequencyIsUnknown) {
  const auto s = sample([](double t) { return 0.4 + 0.1 * std::sin(2 * pi * t / 5.0); }, 50.0, 0.05, 0.5);
  const auto r = classify(s, false);
  EXPECT_EQ(r.regime, MotionRegime::swinging);
  EXPECT_TRUE(std::isnan(r.tank_treading_frequency));
  EXPECT_TRUE(r.sequence.empty()) << r.sequence;  // one regime: no change to report
  EXPECT_TRUE(std::isnan(r.changed_at));
}

// Catches: tumbling that turns into swinging (a start-up longer than the discarded fifth) reported
// as swinging without saying so, or the change put at the wrong event.
TEST(Motion, TumblingThenSwingingSaysWhen) {
  const double T0 = 40;
  const auto theta = [&](double t) {
    const double at_T0 = 0.45 - pi * T0 / 8;  // tumbling at pi/8 per unit, then swinging from a maximum
    return t < T0 ? 0.45 - pi * t / 8 : at_T0 - 0.15 + 0.15 * std::cos(2 * pi * (t - T0) / 5.0);
  };
  const auto r = classify(sample(theta, 100.0));
  EXPECT_EQ(r.regime, MotionRegime::swinging) << r.reason;
  EXPECT_EQ(r.sequence, "tumbling -> swinging");
  // Flips where theta = -pi/2 - k pi: t = 8 (0.45 + pi/2 + k pi) / pi; the last before T0 is k = 4.
  EXPECT_NEAR(r.changed_at, 8 * (0.45 + pi / 2 + 4 * pi) / pi, 0.05);
  EXPECT_NEAR(r.period, 5.0, 0.05);
}

// Catches: confident answers from too little data.
TEST(Motion, ShortOrAmbiguousSeriesAreUndetermined) {
  // Too few rows.
  const auto few = sample([](double t) { return 0.3 + 0.1 * std::sin(t); }, 0.2);
  auto r = classify(few);
  EXPECT_EQ(r.regime, MotionRegime::undetermined);
  EXPECT_NE(r.reason.find("need at least"), std::string::npos) << r.reason;
  // Less than one swinging period after the start-up.
  r = classify(sample([](double t) { return 0.3 + 0.1 * std::sin(2 * pi * t / 20.0); }, 15.0));
  EXPECT_EQ(r.regime, MotionRegime::undetermined) << r.reason;
  // Still relaxing: theta drifts without reversal.
  r = classify(sample([](double t) { return 0.8 - 0.02 * t; }, 20.0));
  EXPECT_EQ(r.regime, MotionRegime::undetermined) << r.reason;
  EXPECT_NE(r.reason.find("still relaxing"), std::string::npos) << r.reason;
  // Part of a flip: theta falls by less than pi.
  r = classify(sample([](double t) { return 0.5 - 0.2 * t; }, 12.0));
  EXPECT_EQ(r.regime, MotionRegime::undetermined) << r.reason;
  // Mismatched lengths.
  r = classify_motion({0, 1, 2}, {0, 1});
  EXPECT_EQ(r.regime, MotionRegime::undetermined);
}

// Catches: an oscillating axis with a membrane that does not tank-tread
// passed off as ordinary swinging without a word.
TEST(Motion, SwingingWithoutTankTreadingIsNoted) {
  const auto s = sample([](double t) { return 0.4 + 0.1 * std::sin(2 * pi * t / 5.0); }, 50.0, 0.05, 0.0);
  const auto r = classify(s);
  EXPECT_EQ(r.regime, MotionRegime::swinging);
  EXPECT_NE(r.reason.find("does not tank-tread"), std::string::npos) << r.reason;
}

// Catches: a capsule that approaches its steady angle slowly (a sphere,
// Fig. 9) left undetermined although it has settled over the later half.
TEST(Motion, SteadyAfterASlowApproach) {
  const auto s = sample([](double t) { return 0.45 - 0.2 * std::exp(-t / 2.0); }, 20.0, 0.05, 0.3);
  const auto r = classify(s);
  EXPECT_EQ(r.regime, MotionRegime::steady) << r.reason;
  EXPECT_NEAR(r.mean_theta, 0.45, 1e-3);
  EXPECT_NEAR(r.tank_treading_frequency, 0.3, 1e-3);
}
