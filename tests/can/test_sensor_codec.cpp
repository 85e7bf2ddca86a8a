// Sensor PGNs: byte-exact frames from can-notes.md, field limits, not-available, non-finite.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "can/codec.hpp"
#include "can/pgn.hpp"
#include "can_test_support.hpp"

namespace usv::can {
namespace {

using test::expect_near;
using test::frame;
constexpr double kNanValue = std::numeric_limits<double>::quiet_NaN();
const Identifier kSrc23Prio2{2, 0, 0x23, 255};
const Identifier kSrc23Prio3{3, 0, 0x23, 255};

TEST(CanPosition, ByteExactAgainstCanNotes) {
  hal::CanFrame f;
  ASSERT_EQ(encode(PositionRapid{60.1234567, 24.9876543}, kSrc23Prio2, f), CodecStatus::kOk);
  EXPECT_EQ(f, frame(0x09F80123, {0x87, 0x1C, 0xD6, 0x23, 0x3F, 0xD0, 0xE4, 0x0E}));
  PositionRapid back;
  ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
  expect_near(back.latitude_deg, 60.1234567, 1e-12);
  expect_near(back.longitude_deg, 24.9876543, 1e-12);
}

TEST(CanPosition, LimitsNotAvailableAndNaN) {
  hal::CanFrame f;
  EXPECT_EQ(encode(PositionRapid{90.0, 180.0}, {}, f), CodecStatus::kOk);
  EXPECT_EQ(encode(PositionRapid{-90.0, -180.0}, {}, f), CodecStatus::kOk);
  EXPECT_EQ(encode(PositionRapid{90.0000001, 0.0}, {}, f), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode(PositionRapid{0.0, -180.0000001}, {}, f), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode(PositionRapid{kNanValue, 0.0}, {}, f), CodecStatus::kNotFinite);
  EXPECT_EQ(encode(PositionRapid{0.0, std::numeric_limits<double>::infinity()}, {}, f), CodecStatus::kNotFinite);
  ASSERT_EQ(encode(PositionRapid{}, {}, f), CodecStatus::kOk);
  EXPECT_EQ(f, frame(pack_identifier({6, kPgnPositionRapid, 254, 255}),
                     {0xFF, 0xFF, 0xFF, 0x7F, 0xFF, 0xFF, 0xFF, 0x7F}));
  PositionRapid back{1.0, 2.0};
  ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
  EXPECT_FALSE(back.latitude_deg.has_value());
  EXPECT_FALSE(back.longitude_deg.has_value());
  EXPECT_EQ(decode(f.data.data(), 7, back), CodecStatus::kBadLength);
  EXPECT_EQ(encode(PositionRapid{}, {2, kPgnAttitude, 1, 255}, f), CodecStatus::kWrongPgn);
}

TEST(CanAttitude, ByteExactAgainstCanNotes) {
  hal::CanFrame f;
  ASSERT_EQ(encode(Attitude{1, 0.5, -0.01, 0.1}, kSrc23Prio3, f), CodecStatus::kOk);
  EXPECT_EQ(f, frame(0x0DF11923, {0x01, 0x88, 0x13, 0x9C, 0xFF, 0xE8, 0x03, 0xFF}));
  Attitude back;
  ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
  EXPECT_EQ(back.sid, 1);
  expect_near(back.yaw_rad, 0.5, 1e-12);
  expect_near(back.pitch_rad, -0.01, 1e-12);
  expect_near(back.roll_rad, 0.1, 1e-12);
}

TEST(CanAttitude, LimitsNotAvailableAndNaN) {
  hal::CanFrame f;
  Attitude back;
  ASSERT_EQ(encode(Attitude{0, 3.2764, -3.2768, std::nullopt}, {}, f), CodecStatus::kOk);
  ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
  expect_near(back.yaw_rad, 3.2764, 1e-12);
  expect_near(back.pitch_rad, -3.2768, 1e-12);
  EXPECT_FALSE(back.roll_rad.has_value());
  EXPECT_EQ(encode(Attitude{0, 3.2765, 0.0, 0.0}, {}, f), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode(Attitude{0, 0.0, -3.2769, 0.0}, {}, f), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode(Attitude{0, 0.0, 0.0, kNanValue}, {}, f), CodecStatus::kNotFinite);
  // Error (0x7FFE) and reserved (0x7FFD) raw values are not numbers either.
  const hal::CanFrame raw = frame(0, {0x01, 0xFE, 0x7F, 0xFD, 0x7F, 0xFC, 0x7F, 0xFF});
  ASSERT_EQ(decode(raw.data.data(), raw.length, back), CodecStatus::kOk);
  EXPECT_FALSE(back.yaw_rad.has_value());
  EXPECT_FALSE(back.pitch_rad.has_value());
  expect_near(back.roll_rad, 3.2764, 1e-12);
}

TEST(CanRateOfTurn, ByteExactAndLimits) {
  hal::CanFrame f;
  ASSERT_EQ(encode(RateOfTurn{7, 0.1}, kSrc23Prio2, f), CodecStatus::kOk);
  EXPECT_EQ(f, frame(0x09F11323, {0x07, 0x00, 0xD4, 0x30, 0x00, 0xFF, 0xFF, 0xFF}));
  RateOfTurn back;
  const double max = 2147483644.0 * 3.125e-8, min = -2147483648.0 * 3.125e-8;
  ASSERT_EQ(encode(RateOfTurn{0, max}, {}, f), CodecStatus::kOk);
  ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
  expect_near(back.rate_radps, max, 1e-12);
  ASSERT_EQ(encode(RateOfTurn{0, min}, {}, f), CodecStatus::kOk);
  ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
  expect_near(back.rate_radps, min, 1e-12);
  EXPECT_EQ(encode(RateOfTurn{0, max + 3.125e-8}, {}, f), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode(RateOfTurn{0, min - 3.125e-8}, {}, f), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode(RateOfTurn{0, kNanValue}, {}, f), CodecStatus::kNotFinite);
  ASSERT_EQ(encode(RateOfTurn{}, {}, f), CodecStatus::kOk);
  ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
  EXPECT_EQ(back.sid, 255);
  EXPECT_FALSE(back.rate_radps.has_value());
}

TEST(CanSpeedComponents, ByteExactTwoFrames) {
  FastPacketFrames frames;
  SpeedComponents msg;
  msg.water_longitudinal_mps = 1.5;
  msg.water_transverse_mps = -0.2;
  msg.ground_longitudinal_mps = 1.6;
  ASSERT_EQ(encode(msg, kSrc23Prio2, 0, frames), CodecStatus::kOk);
  ASSERT_EQ(frames.count, 2);
  EXPECT_EQ(frames.frames[0], frame(0x09FE1223, {0x00, 0x0C, 0xDC, 0x05, 0x38, 0xFF, 0x40, 0x06}));
  EXPECT_EQ(frames.frames[1], frame(0x09FE1223, {0x01, 0xFF, 0x7F, 0xFF, 0x7F, 0xFF, 0x7F, 0xFF}));
}

TEST(CanSpeedComponents, RoundTripLimitsAndNaN) {
  std::uint8_t payload[kFastPacketMaxBytes];
  std::size_t length = 0;
  SpeedComponents msg{32.764, -32.768, 0.0, -0.001, 0.001, std::nullopt};
  ASSERT_EQ(encode_payload(msg, payload, length), CodecStatus::kOk);
  ASSERT_EQ(length, 12u);
  SpeedComponents back;
  ASSERT_EQ(decode(payload, length, back), CodecStatus::kOk);
  expect_near(back.water_longitudinal_mps, 32.764, 1e-12);
  expect_near(back.water_transverse_mps, -32.768, 1e-12);
  expect_near(back.ground_transverse_mps, -0.001, 1e-12);
  expect_near(back.stern_water_mps, 0.001, 1e-12);
  EXPECT_FALSE(back.stern_ground_mps.has_value());
  EXPECT_EQ(decode(payload, 11, back), CodecStatus::kBadLength);
  FastPacketFrames frames;
  msg.ground_longitudinal_mps = 32.765;
  EXPECT_EQ(encode(msg, {}, 0, frames), CodecStatus::kOutOfRange);
  msg.ground_longitudinal_mps = -32.769;
  EXPECT_EQ(encode(msg, {}, 0, frames), CodecStatus::kOutOfRange);
  msg.ground_longitudinal_mps = kNanValue;
  EXPECT_EQ(encode(msg, {}, 0, frames), CodecStatus::kNotFinite);
  EXPECT_EQ(frames.count, 0);  // untouched on failure
  EXPECT_EQ(encode(SpeedComponents{}, {}, 8, frames), CodecStatus::kOutOfRange);
}

TEST(CanRollRate, ProprietaryRoundTripAndHeader) {
  hal::CanFrame f;
  ASSERT_EQ(encode(RollRate{9, -0.25}, {2, 0, 0x23, 255}, f), CodecStatus::kOk);
  EXPECT_EQ(f.id, 0x08FF1023u);
  EXPECT_EQ(f.data[0], 0xFC);
  EXPECT_EQ(f.data[1], 0x9F);
  EXPECT_EQ(f.data[7], 0xFF);
  RollRate back;
  ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
  EXPECT_EQ(back.sid, 9);
  expect_near(back.roll_rate_radps, -0.25, 1e-12);
  const double max = 2147483644.0 * 3.125e-8;
  EXPECT_EQ(encode(RollRate{0, max}, {}, f), CodecStatus::kOk);
  EXPECT_EQ(encode(RollRate{0, max + 3.125e-8}, {}, f), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode(RollRate{0, kNanValue}, {}, f), CodecStatus::kNotFinite);
  ASSERT_EQ(encode(RollRate{}, {}, f), CodecStatus::kOk);
  ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
  EXPECT_FALSE(back.roll_rate_radps.has_value());
  f.data[0] = 0x00;  // another manufacturer
  EXPECT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kBadHeader);
  f.data[0] = 0xFC;
  f.data[1] = 0x1F;  // industry 0 instead of marine
  EXPECT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kBadHeader);
}

}  // namespace
}  // namespace usv::can
