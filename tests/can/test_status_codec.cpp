// Controller status (proprietary single frame) and the enumeration names.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include "can/codec.hpp"
#include "can/pgn.hpp"
#include "can_test_support.hpp"

namespace usv::can {
namespace {

using test::expect_near;

TEST(CanControllerStatus, RoundTripAtLimits) {
  ControllerStatus msg;
  msg.mode = ControllerMode::kStopped;
  msg.reason = FailsafeReason::kBusDown;
  msg.solver_status = 255;
  msg.solver_iterations = 255;
  msg.fallback = true;
  msg.step_time_s = 0.65532;
  msg.overrun_count = 255;
  hal::CanFrame f;
  ASSERT_EQ(encode(msg, {6, 0, 0x23, 255}, f), CodecStatus::kOk);
  EXPECT_EQ(f.id, 0x18FF1223u);
  ControllerStatus back;
  ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
  EXPECT_EQ(back.mode, ControllerMode::kStopped);
  EXPECT_EQ(back.reason, FailsafeReason::kBusDown);
  EXPECT_EQ(back.solver_status, 255);
  EXPECT_EQ(back.solver_iterations, 255);
  EXPECT_TRUE(back.fallback);
  expect_near(back.step_time_s, 0.65532, 1e-12);
  EXPECT_EQ(back.overrun_count, 255);

  msg = ControllerStatus{};
  msg.step_time_s = 0.0;
  ASSERT_EQ(encode(msg, {}, f), CodecStatus::kOk);
  ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
  EXPECT_EQ(back.mode, ControllerMode::kStartup);
  EXPECT_EQ(back.reason, FailsafeReason::kNone);
  EXPECT_FALSE(back.fallback);
  expect_near(back.step_time_s, 0.0, 1e-12);
}

TEST(CanControllerStatus, OutOfRangeNotAvailableAndWrap) {
  hal::CanFrame f;
  ControllerStatus msg;
  msg.step_time_s = 0.65533;
  EXPECT_EQ(encode(msg, {}, f), CodecStatus::kOutOfRange);
  msg.step_time_s = -0.00001;
  EXPECT_EQ(encode(msg, {}, f), CodecStatus::kOutOfRange);
  msg.step_time_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(encode(msg, {}, f), CodecStatus::kNotFinite);
  msg.step_time_s = std::nullopt;
  msg.reason = static_cast<FailsafeReason>(kFailsafeReasonCount);
  EXPECT_EQ(encode(msg, {}, f), CodecStatus::kOutOfRange);
  msg.reason = FailsafeReason::kNone;
  msg.mode = static_cast<ControllerMode>(4);
  EXPECT_EQ(encode(msg, {}, f), CodecStatus::kOutOfRange);
  msg.mode = ControllerMode::kFailsafe;
  msg.overrun_count = 256 + 9;  // rolling counter: sent modulo 256
  ASSERT_EQ(encode(msg, {}, f), CodecStatus::kOk);
  ControllerStatus back;
  ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
  EXPECT_EQ(back.overrun_count, 9);
  EXPECT_FALSE(back.step_time_s.has_value());
  EXPECT_EQ(back.mode, ControllerMode::kFailsafe);
  f.data[2] = static_cast<std::uint8_t>((f.data[2] & ~0x7Cu) | (20u << 2));  // unknown reason
  EXPECT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOutOfRange);
}

TEST(CanNames, EveryEnumeratorHasAName) {
  for (int s = 0; s <= static_cast<int>(CodecStatus::kSequenceError); ++s) {
    EXPECT_STRNE(to_string(static_cast<CodecStatus>(s)), "unknown");
  }
  for (int m = 0; m < 4; ++m) EXPECT_STRNE(to_string(static_cast<ControllerMode>(m)), "unknown");
  for (int r = 0; r < kFailsafeReasonCount; ++r) EXPECT_STRNE(to_string(static_cast<FailsafeReason>(r)), "unknown");
  EXPECT_STREQ(to_string(CodecStatus::kOutOfRange), "out_of_range");
  EXPECT_STREQ(to_string(FailsafeReason::kLeaderStale), "leader_stale");
}

}  // namespace
}  // namespace usv::can
