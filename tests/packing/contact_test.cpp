// The Perram-Wertheim contact function. Catches: a wrong inverse or shape
// matrix (spheres and aligned ellipsoids have closed forms), rotations
// applied the wrong way round, and an early exit of `separated` that gives
// another answer than the full maximisation.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "capsflow/packing/contact.hpp"
#include "capsflow/packing/random.hpp"

using namespace capsflow;
using namespace capsflow::packing;

TEST(Contact, SpheresTouchAtTheSumOfTheRadii) {
  // Spheres of radii a and b at distance d: F = d^2 / (a + b)^2.
  const Mat3 A = shape_matrix(Mat3::identity(), {1, 1, 1}), B = shape_matrix(Mat3::identity(), {2, 2, 2});
  for (double d : {1.0, 2.9, 3.0, 3.1, 6.0}) EXPECT_NEAR(contact_function({d, 0, 0}, A, B), d * d / 9.0, 1e-12) << d;
  EXPECT_FALSE(separated({2.999, 0, 0}, A, B));
  EXPECT_TRUE(separated({3.001, 0, 0}, A, B));
}

TEST(Contact, RotatedEllipsoidsTouchWhereTheirAxesSay) {
  // Ellipsoid (2, 0.5, 0.5): side by side along y they touch at 1.0; rotated by
  // 90 degrees about z, its long axis points along y and they touch at 2.5.
  const Mat3 Q = rotation_from_axis_angle({0, 0, 1}, std::numbers::pi / 2);
  const Mat3 A = shape_matrix(Mat3::identity(), {2, 0.5, 0.5});
  const Mat3 B = shape_matrix(Q, {2, 0.5, 0.5});
  EXPECT_NEAR(contact_function({0, 1.0, 0}, A, A), 1.0, 1e-9);
  EXPECT_NEAR(contact_function({0, 2.5, 0}, A, B), 1.0, 1e-9);
  EXPECT_FALSE(separated({0, 2.4, 0}, A, B));
  EXPECT_TRUE(separated({0, 2.6, 0}, A, B));
}

TEST(Contact, EarlyDecisionAgreesWithTheMaximum) {
  Random rng(7);
  int both = 0;
  for (int k = 0; k < 2000; ++k) {
    const Mat3 QA = rotation_from_axis_angle({rng.uniform(-1, 1), rng.uniform(-1, 1), 1.0}, rng.uniform(0, 6.3));
    const Mat3 QB = rotation_from_axis_angle({1.0, rng.uniform(-1, 1), rng.uniform(-1, 1)}, rng.uniform(0, 6.3));
    const Mat3 A = shape_matrix(QA, {1.5, 1.5, 0.75}), B = shape_matrix(QB, {1.5, 1.5, 0.75});
    const Vec3 r{rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3)};
    const double F = contact_function(r, A, B);
    if (std::abs(F - 1.0) < 1e-6) continue;  // too close to call either way
    EXPECT_EQ(separated(r, A, B), F >= 1.0) << "F = " << F;
    both += F >= 1.0;
  }
  EXPECT_GT(both, 100);  // both answers occurred
}
