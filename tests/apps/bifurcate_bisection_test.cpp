// Bisection for y0c on stub outcome functions, without runs. Catches: a
// bracket that does not contain the threshold, a wrong stopping rule or
// evaluation count, ends that are not checked, an outcome that is neither
// reversing nor crossing taken as one of them, and queries issued while
// outcomes are outstanding.
#include "bifurcate_bisection.hpp"

#include <gtest/gtest.h>

#include <cmath>

using capsflow::app::bisect;
using capsflow::app::Bisection;

namespace {
std::string threshold_at(double y0c, double y) { return y < y0c ? "reversing" : "crossing"; }
}  // namespace

TEST(Bisection, FindsAKnownThreshold) {
  for (double y0c : {0.07, 0.37, 0.93}) {
    const auto b = bisect(0.05, 1.0, 0.01, 50, [&](double y) { return threshold_at(y0c, y); });
    ASSERT_TRUE(b.converged()) << b.message();
    EXPECT_LE(b.low(), y0c);
    EXPECT_GE(b.high(), y0c);
    EXPECT_LE(b.high() - b.low(), 0.01);
    EXPECT_NEAR(b.critical(), y0c, 0.005);
    // Two ends, then halving 0.95 down to <= 0.01: ceil(log2(95)) = 7 midpoints.
    EXPECT_EQ(b.evaluations(), 2 + 7);
  }
}

TEST(Bisection, EndsAreQueriedTogetherThenOneMidpointAtATime) {
  Bisection b(0.0, 1.0, 0.2, 50);
  const auto first = b.queries();
  ASSERT_EQ(first.size(), 2u);
  EXPECT_TRUE(b.queries().empty());  // waiting for both
  b.record(first[1], "crossing");
  EXPECT_TRUE(b.queries().empty());  // still waiting for the lower end
  b.record(first[0], "reversing");
  const auto mid = b.queries();
  ASSERT_EQ(mid.size(), 1u);
  EXPECT_DOUBLE_EQ(mid[0], 0.5);
  b.record(0.5, "reversing");
  EXPECT_EQ(b.queries(), std::vector<double>{0.75});
  b.record(0.75, "crossing");
  EXPECT_EQ(b.queries(), std::vector<double>{0.625});
  b.record(0.625, "crossing");
  EXPECT_TRUE(b.queries().empty());  // [0.5, 0.625] is within 0.2
  EXPECT_TRUE(b.done());
  EXPECT_TRUE(b.converged());
  EXPECT_DOUBLE_EQ(b.low(), 0.5);
  EXPECT_DOUBLE_EQ(b.high(), 0.625);
}

TEST(Bisection, WrongEndsStopWithAMessage) {
  auto b = bisect(0.5, 1.0, 0.01, 50, [](double) { return std::string("crossing"); });
  EXPECT_FALSE(b.converged());
  EXPECT_NE(b.message().find("lower end"), std::string::npos) << b.message();
  b = bisect(0.05, 0.2, 0.01, 50, [](double) { return std::string("reversing"); });
  EXPECT_FALSE(b.converged());
  EXPECT_NE(b.message().find("upper end"), std::string::npos) << b.message();
}

TEST(Bisection, OtherOutcomeStops) {
  const auto b = bisect(0.0, 1.0, 0.01, 50, [](double y) {
    return y < 0.3 ? std::string("reversing") : y < 0.6 ? std::string("rotation") : std::string("crossing");
  });
  EXPECT_FALSE(b.converged());
  EXPECT_NE(b.message().find("rotation"), std::string::npos) << b.message();
  EXPECT_EQ(b.evaluations(), 3);  // ends, then 0.5 gave rotation
}

// Tumbling red cells orbit each other between the reversing and the crossing
// offsets (Le & Tan's Fig. 15): with rotation counted on the reversing side the
// search finds the lower edge of the crossing range, and a lower end that
// rotates is accepted. Catches: an outcome list that is ignored, or only its
// first name used.
TEST(Bisection, OutcomesCountedOnTheReversingSide) {
  const auto outcome = [](double y) {
    return std::string(y < 0.25 ? "reversing" : y < 0.4 ? "rotation" : "crossing");
  };
  for (double low : {0.0, 0.3}) {  // a reversing and a rotating lower end
    Bisection b(low, 1.0, 0.01, 50, {"reversing", "rotation"}, {"crossing"});
    for (auto q = b.queries(); !q.empty(); q = b.queries())
      for (double y : q) b.record(y, outcome(y));
    ASSERT_TRUE(b.converged()) << b.message();
    EXPECT_NEAR(b.critical(), 0.4, 0.01);
  }
  // The same outcomes with the default lists stop at the first rotation, naming both sides.
  Bisection plain(0.0, 1.0, 0.01, 50);
  for (auto q = plain.queries(); !q.empty(); q = plain.queries())
    for (double y : q) plain.record(y, outcome(y));
  EXPECT_FALSE(plain.converged());
  // And a lower end outside the list says what it expected.
  Bisection wrong(0.3, 1.0, 0.01, 50, {"reversing"}, {"crossing", "collision"});
  for (auto q = wrong.queries(); !q.empty(); q = wrong.queries())
    for (double y : q) wrong.record(y, outcome(y));
  EXPECT_NE(wrong.message().find("gave rotation, not reversing"), std::string::npos) << wrong.message();
}

TEST(Bisection, EvaluationLimit) {
  const auto b = bisect(0.0, 1.0, 1e-9, 6, [](double y) { return threshold_at(0.3, y); });
  EXPECT_FALSE(b.converged());
  EXPECT_EQ(b.evaluations(), 6);
  EXPECT_LE(b.low(), 0.3);
  EXPECT_GE(b.high(), 0.3);
}
