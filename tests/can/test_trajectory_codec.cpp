// Leader trajectory (proprietary fast-packet): round trip, quantization, limits, sizes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "can/codec.hpp"
#include "can/pgn.hpp"
#include "trajectory_fixture.hpp"

namespace usv::can {
namespace {

CodecStatus encode_one(const LeaderTrajectory& t) {
  std::uint8_t payload[kFastPacketMaxBytes];
  std::size_t length = 0;
  return encode_payload(t, payload, length);
}

TEST(CanTrajectory, FullRoundTripWithinHalfResolution) {
  const LeaderTrajectory t = test::make_trajectory(42);
  FastPacketFrames frames;
  ASSERT_EQ(encode(t, {3, 0, 0x30, 255}, 5, frames), CodecStatus::kOk);
  EXPECT_EQ(frames.count, 31);  // 211 bytes = 6 + 30 * 7 (last frame padded)
  EXPECT_EQ(frames.frames[0].data[1], 211);
  EXPECT_EQ(frames.frames[0].id, 0x0DFF1030u);

  std::uint8_t payload[kFastPacketMaxBytes];
  std::size_t length = 0;
  ASSERT_EQ(encode_payload(t, payload, length), CodecStatus::kOk);
  ASSERT_EQ(length, 211u);
  ASSERT_EQ(length, trajectory_payload_bytes(11));
  LeaderTrajectory back;
  ASSERT_EQ(decode(payload, length, back), CodecStatus::kOk);
  EXPECT_EQ(back.time_ms, t.time_ms);
  EXPECT_EQ(back.stride_steps, 2);
  EXPECT_EQ(back.flags, 0x5A);
  ASSERT_EQ(back.count, 11);
  for (int i = 0; i < kTrajectoryMaxPoints; ++i) {
    const auto& a = t.points[i];
    const auto& b = back.points[i];
    EXPECT_NEAR(a.x_m, b.x_m, 0.5e-3 + 1e-12) << i;
    EXPECT_NEAR(a.y_m, b.y_m, 0.5e-3 + 1e-12) << i;
    EXPECT_NEAR(a.vx_mps, b.vx_mps, 0.5e-3 + 1e-12);
    EXPECT_NEAR(a.vy_mps, b.vy_mps, 0.5e-3 + 1e-12);
    EXPECT_NEAR(a.ax_mps2, b.ax_mps2, 0.5e-4 + 1e-12);
    EXPECT_NEAR(a.ay_mps2, b.ay_mps2, 0.5e-4 + 1e-12);
    EXPECT_NEAR(a.heading_rad, b.heading_rad, 0.5e-4 + 1e-12);
    EXPECT_NEAR(a.heading_rate_radps, b.heading_rate_radps, 0.5e-4 + 1e-12);
    EXPECT_NEAR(a.heading_accel_radps2, b.heading_accel_radps2, 0.5e-4 + 1e-12);
  }
}

TEST(CanTrajectory, HeadingWrapsIntoZeroTwoPi) {
  LeaderTrajectory t;
  t.count = 3;
  t.points[0].heading_rad = -0.5;
  t.points[1].heading_rad = 2.0 * std::numbers::pi + 0.25;
  t.points[2].heading_rad = 2.0 * std::numbers::pi - 1e-6;  // rounds to 2 pi -> 0
  std::uint8_t payload[kFastPacketMaxBytes];
  std::size_t length = 0;
  ASSERT_EQ(encode_payload(t, payload, length), CodecStatus::kOk);
  LeaderTrajectory back;
  ASSERT_EQ(decode(payload, length, back), CodecStatus::kOk);
  EXPECT_NEAR(back.points[0].heading_rad, 2.0 * std::numbers::pi - 0.5, 1e-4);
  EXPECT_NEAR(back.points[1].heading_rad, 0.25, 1e-4);
  EXPECT_EQ(back.points[2].heading_rad, 0.0);
}

TEST(CanTrajectory, LimitsOfEveryField) {
  LeaderTrajectory t;
  t.count = 2;
  t.points[0].x_m = 2147483.644;
  t.points[0].y_m = -2147483.648;
  t.points[1].x_m = t.points[0].x_m - 32.768;
  t.points[1].y_m = t.points[0].y_m + 32.764;
  t.points[1].vx_mps = 32.764;
  t.points[1].vy_mps = -32.768;
  t.points[1].ax_mps2 = 3.2764;
  t.points[1].ay_mps2 = -3.2768;
  t.points[1].heading_rate_radps = 3.2764;
  t.points[1].heading_accel_radps2 = -3.2768;
  std::uint8_t payload[kFastPacketMaxBytes];
  std::size_t length = 0;
  ASSERT_EQ(encode_payload(t, payload, length), CodecStatus::kOk);
  EXPECT_EQ(length, trajectory_payload_bytes(2));
  LeaderTrajectory back;
  ASSERT_EQ(decode(payload, length, back), CodecStatus::kOk);
  EXPECT_NEAR(back.points[1].x_m, t.points[1].x_m, 1e-6);
  EXPECT_NEAR(back.points[1].y_m, t.points[1].y_m, 1e-6);
  EXPECT_NEAR(back.points[1].ay_mps2, -3.2768, 1e-12);

  auto bad = t;
  bad.points[0].x_m = 2147483.645;
  EXPECT_EQ(encode_one(bad), CodecStatus::kOutOfRange);
  bad = t;
  bad.points[1].x_m = t.points[0].x_m - 32.769;
  EXPECT_EQ(encode_one(bad), CodecStatus::kOutOfRange);
  bad = t;
  bad.points[1].y_m = t.points[0].y_m + 32.765;
  EXPECT_EQ(encode_one(bad), CodecStatus::kOutOfRange);
  bad = t;
  bad.points[1].vx_mps = 32.765;
  EXPECT_EQ(encode_one(bad), CodecStatus::kOutOfRange);
  bad = t;
  bad.points[1].ax_mps2 = 3.2765;
  EXPECT_EQ(encode_one(bad), CodecStatus::kOutOfRange);
  bad = t;
  bad.points[1].heading_accel_radps2 = -3.2769;
  EXPECT_EQ(encode_one(bad), CodecStatus::kOutOfRange);
  bad = t;
  bad.points[1].heading_rad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(encode_one(bad), CodecStatus::kNotFinite);
  bad = t;
  bad.points[0].vy_mps = std::numeric_limits<double>::infinity();
  EXPECT_EQ(encode_one(bad), CodecStatus::kNotFinite);
  bad = t;
  bad.count = kTrajectoryMaxPoints + 1;
  EXPECT_EQ(encode_one(bad), CodecStatus::kOutOfRange);
}

TEST(CanTrajectory, DecodeRejectsBadPayloads) {
  const LeaderTrajectory t = test::make_trajectory(7);
  std::uint8_t payload[kFastPacketMaxBytes];
  std::size_t length = 0;
  ASSERT_EQ(encode_payload(t, payload, length), CodecStatus::kOk);
  LeaderTrajectory back;
  EXPECT_EQ(decode(payload, length - 1, back), CodecStatus::kBadLength);
  payload[8] = 12;
  EXPECT_EQ(decode(payload, length, back), CodecStatus::kOutOfRange);
  payload[8] = 11;
  payload[9 + 8] = 0xFF;  // vx of point 0 = 0x7FFF: not available where a number is required
  payload[9 + 9] = 0x7F;
  EXPECT_EQ(decode(payload, length, back), CodecStatus::kOutOfRange);
  payload[1] = 0x00;
  EXPECT_EQ(decode(payload, length, back), CodecStatus::kBadHeader);
  // An empty trajectory is 9 bytes and valid.
  LeaderTrajectory empty;
  ASSERT_EQ(encode_payload(empty, payload, length), CodecStatus::kOk);
  EXPECT_EQ(length, 9u);
  ASSERT_EQ(decode(payload, length, back), CodecStatus::kOk);
  EXPECT_EQ(back.count, 0);
}

}  // namespace
}  // namespace usv::can
