#include <gtest/gtest.h>

#include <limits>

#include "formation/input_limits.hpp"

namespace usv {
namespace {

TEST(InputLimits, ClipsTheIncrementThenTheAbsoluteValue) {
  const InputLimits limits;
  const Input prev(45.0, 0.0, -9.0);
  const Input out = apply_input_limits(limits, Input(100.0, 5.0, -20.0), prev);
  EXPECT_DOUBLE_EQ(out[0], 50.0);   // +10 allowed, capped at 50
  EXPECT_DOUBLE_EQ(out[1], 1.0);    // +1 per step
  EXPECT_DOUBLE_EQ(out[2], -10.0);  // -4 allowed, capped at -10
  EXPECT_TRUE(within_input_limits(limits, out, prev));
}

TEST(InputLimits, ReplacesANonFiniteCommandByThePreviousInput) {
  const InputLimits limits;
  const Input prev(10.0, 0.5, 1.0);
  const Input out = apply_input_limits(limits, Input(std::numeric_limits<double>::quiet_NaN(), 0.5, 1.0), prev);
  EXPECT_DOUBLE_EQ(out[0], 10.0);
}

TEST(InputLimits, DetectsViolations) {
  const InputLimits limits;
  EXPECT_FALSE(within_input_limits(limits, Input(-0.1, 0.0, 0.0), Input::Zero()));
  EXPECT_FALSE(within_input_limits(limits, Input(10.5, 0.0, 0.0), Input::Zero()));
  EXPECT_FALSE(within_input_limits(limits, Input(0.0, 0.0, 4.5), Input::Zero()));
  EXPECT_TRUE(within_input_limits(limits, Input(10.0, -1.0, 4.0), Input::Zero()));
}

}  // namespace
}  // namespace usv
