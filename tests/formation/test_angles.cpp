// wrap_angle_rad / unwrap_near_rad (control/common/angles.*): the range (-pi, pi], the -pi edge,
// non-finite input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/angles.hpp"

namespace usv {
namespace {

TEST(Angles, WrapsIntoMinusPiExcludedToPiIncluded) {
  EXPECT_DOUBLE_EQ(wrap_angle_rad(0.5), 0.5);
  EXPECT_NEAR(wrap_angle_rad(0.5 + 6 * kPi), 0.5, 1e-12);
  EXPECT_NEAR(wrap_angle_rad(-0.5 - 4 * kPi), -0.5, 1e-12);
  // -pi itself (std::remainder keeps it) maps to +pi, never to -pi.
  EXPECT_EQ(wrap_angle_rad(-kPi), kPi);
  EXPECT_EQ(wrap_angle_rad(kPi), kPi);
  for (int i = -2000; i <= 2000; ++i) {
    const double a = 0.01 * i * kPi;
    const double w = wrap_angle_rad(a);
    EXPECT_GT(w, -kPi) << a;
    EXPECT_LE(w, kPi) << a;
    EXPECT_NEAR(std::remainder(a - w, 2 * kPi), 0.0, 1e-9) << a;  // a multiple of 2 pi apart
  }
}

TEST(Angles, NonFiniteInputIsReturnedUnchanged) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(wrap_angle_rad(inf), inf);
  EXPECT_EQ(wrap_angle_rad(-inf), -inf);
  EXPECT_TRUE(std::isnan(wrap_angle_rad(std::numeric_limits<double>::quiet_NaN())));
}

TEST(Angles, UnwrapNearIsWithinPiOfTheReference) {
  EXPECT_NEAR(unwrap_near_rad(0.1, 6.2), 0.1 + 2 * kPi, 1e-12);
  EXPECT_NEAR(unwrap_near_rad(-3.0, 3.0), -3.0 + 2 * kPi, 1e-12);
  EXPECT_NEAR(unwrap_near_rad(1.0, -20.0), 1.0 - 6 * kPi, 1e-12);
}

}  // namespace
}  // namespace usv
