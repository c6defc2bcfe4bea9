// Catches: wrong ETA arithmetic, rate computed from the wrong step origin
// (resumed runs), a terminal line that scrolls instead of redrawing, and log
// output that floods a file.
#include "capsflow/io/progress.hpp"

#include <gtest/gtest.h>

#include <sstream>

using namespace capsflow::io;

TEST(Eta, ProportionalToRemainingSimulatedTime) {
  EXPECT_FALSE(eta_seconds(0.0, 10.0, 0.0, 5.0).has_value());
  EXPECT_DOUBLE_EQ(*eta_seconds(0.0, 10.0, 2.5, 30.0), 90.0);
  EXPECT_DOUBLE_EQ(*eta_seconds(5.0, 10.0, 7.5, 10.0), 10.0);  // resumed at t = 5
  EXPECT_DOUBLE_EQ(*eta_seconds(0.0, 10.0, 10.0, 30.0), 0.0);
}

TEST(FormatDuration, Units) {
  EXPECT_EQ(format_duration(0.4), "0s");
  EXPECT_EQ(format_duration(59.4), "59s");
  EXPECT_EQ(format_duration(187), "3m07s");
  EXPECT_EQ(format_duration(7500), "2h05m");
  EXPECT_EQ(format_duration(3 * 86400 + 4 * 3600 + 10), "3d04h");
}

TEST(Progress, LineHasStepTimeRateAndEta) {
  double now = 100.0;
  std::ostringstream out;
  Progress p(0.0, 10.0, 1000, out, {}, [&] { return now; });
  now = 110.0;  // 10 s for 200 steps and 2.5 units of time
  EXPECT_EQ(p.line(1200, 2.5), "step 1200  t 2.5 / 10 (25.0%)  20 steps/s  ETA 30s");
}

TEST(Progress, PlainOutputIsRateLimited) {
  double now = 0.0;
  std::ostringstream out;
  Progress p(0.0, 1.0, 0, out, Progress::Options{false, 0.5, 60.0}, [&] { return now; });
  for (int i = 1; i <= 100; ++i) {
    now = i;  // one second per step
    p.update(i, i / 100.0);
  }
  p.finish(100, 1.0);
  const std::string s = out.str();
  EXPECT_EQ(std::count(s.begin(), s.end(), '\n'), 2) << s;  // at 60 s and the final line
  EXPECT_EQ(s.find('\r'), std::string::npos);
}

TEST(Progress, TerminalRedrawsInPlace) {
  double now = 0.0;
  std::ostringstream out;
  Progress p(0.0, 1.0, 0, out, Progress::Options{true, 0.5, 60.0}, [&] { return now; });
  now = 1.0;
  p.update(10, 0.5);
  p.finish(20, 1.0);
  const std::string s = out.str();
  EXPECT_EQ(std::count(s.begin(), s.end(), '\r'), 2);
  EXPECT_EQ(std::count(s.begin(), s.end(), '\n'), 1) << "only the finish ends the line";
}
