// Sensor PGNs: byte-exact frames from can-notes.md (127250, 129026, 128259: computed from canboat's
// layout and decoded so by canboatjs 3.20), field limits, not-available, non-finite.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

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

// canboatjs 3.20 analyzerjs: {"SID":1,"Heading":1.5,"Deviation":-0.01,"Variation":0.1,
// "Reference":"Magnetic"}. Heading 15000 = 0x3A98, deviation -100 = 0xFF9C, variation 1000 =
// 0x03E8, B7 = reference 1 | reserved bits 2-7 (0xFC).
TEST(CanVesselHeading, ByteExactAsCanboatDecodesIt) {
  hal::CanFrame f;
  ASSERT_EQ(encode(VesselHeading{1, 1.5, -0.01, 0.1, kHeadingReferenceMagnetic}, kSrc23Prio2, f), CodecStatus::kOk);
  EXPECT_EQ(f, frame(0x09F11223, {0x01, 0x98, 0x3A, 0x9C, 0xFF, 0xE8, 0x03, 0xFD}));
  VesselHeading back;
  ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
  EXPECT_EQ(back.sid, 1);
  expect_near(back.heading_rad, 1.5, 1e-12);
  expect_near(back.deviation_rad, -0.01, 1e-12);
  expect_near(back.variation_rad, 0.1, 1e-12);
  EXPECT_EQ(back.reference, kHeadingReferenceMagnetic);
}

TEST(CanVesselHeading, RoundTripAndLimits) {
  hal::CanFrame f;
  VesselHeading back;
  // The ends of canboat's domains: heading [0, 2 pi] (last step 6.2831), deviation and variation
  // +-3.1415926 (last steps +-3.1415).
  for (const VesselHeading& m : {VesselHeading{252, 0.0, 3.1415, -3.1415, kHeadingReferenceTrue},
                                 VesselHeading{0, 6.2831, -3.1415, 3.1415, kHeadingReferenceNotAvailable},
                                 VesselHeading{7, 3.14159, 1e-4, -1e-4, kHeadingReferenceError}}) {
    ASSERT_EQ(encode(m, {}, f), CodecStatus::kOk);
    ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
    EXPECT_EQ(back.sid, m.sid);
    expect_near(back.heading_rad, *m.heading_rad, 0.5e-4);
    expect_near(back.deviation_rad, *m.deviation_rad, 1e-12);
    expect_near(back.variation_rad, *m.variation_rad, 1e-12);
    EXPECT_EQ(back.reference, m.reference);
    EXPECT_EQ(f.data[7] & 0xFC, 0xFC) << "reserved bits are 1";
  }
  ASSERT_EQ(encode(VesselHeading{0, 6.2831, std::nullopt, std::nullopt, 0}, {}, f), CodecStatus::kOk);
  EXPECT_EQ(f.data[1], 0x6F);  // 62831 = 0xF56F
  EXPECT_EQ(f.data[2], 0xF5);
  // 2 pi, and anything within half a step of it, is the direction 0 (raw 62832 = 6.2832 rad would
  // lie beyond canboat's RangeMax 6.2831852, and canboatjs decodes it as null).
  for (double h : {2.0 * std::numbers::pi, 6.28316}) {
    ASSERT_EQ(encode(VesselHeading{0, h, std::nullopt, std::nullopt, 0}, {}, f), CodecStatus::kOk) << h;
    EXPECT_EQ(f.data[1], 0x00) << h;
    EXPECT_EQ(f.data[2], 0x00) << h;
  }
  // One step beyond each end, and a value inside canboat's domain whose step lies beyond it.
  for (const VesselHeading& m : {VesselHeading{0, 6.2832, 0.0, 0.0, 0}, VesselHeading{0, -1e-4, 0.0, 0.0, 0},
                                 VesselHeading{0, 0.0, 3.1416, 0.0, 0}, VesselHeading{0, 0.0, -3.1416, 0.0, 0},
                                 VesselHeading{0, 0.0, 0.0, 3.1416, 0}, VesselHeading{0, 0.0, 0.0, -3.1416, 0},
                                 VesselHeading{0, 0.0, 3.14158, 0.0, 0}, VesselHeading{0, 0.0, 0.0, -3.14158, 0}}) {
    EXPECT_EQ(encode(m, {}, f), CodecStatus::kOutOfRange) << *m.heading_rad << " " << *m.deviation_rad << " "
                                                          << *m.variation_rad;
  }
  EXPECT_EQ(encode(VesselHeading{0, 0.0, 0.0, 0.0, 4}, {}, f), CodecStatus::kOutOfRange);  // 2-bit reference
}

TEST(CanVesselHeading, NotAvailableNaNLengthAndPgn) {
  hal::CanFrame f;
  ASSERT_EQ(encode(VesselHeading{}, {}, f), CodecStatus::kOk);
  EXPECT_EQ(f, frame(pack_identifier({6, kPgnVesselHeading, 254, 255}),
                     {0xFF, 0xFF, 0xFF, 0xFF, 0x7F, 0xFF, 0x7F, 0xFC}));
  VesselHeading back{1, 1.0, 1.0, 1.0, 1};
  ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
  EXPECT_EQ(back.sid, 255);
  EXPECT_FALSE(back.heading_rad.has_value());
  EXPECT_FALSE(back.deviation_rad.has_value());
  EXPECT_FALSE(back.variation_rad.has_value());
  EXPECT_EQ(back.reference, kHeadingReferenceTrue);
  // Error and reserved raw values are not numbers either; the last usable ones are.
  const hal::CanFrame raw = frame(0, {0x01, 0xFE, 0xFF, 0xFD, 0x7F, 0xFC, 0x7F, 0xFF});
  ASSERT_EQ(decode(raw.data.data(), raw.length, back), CodecStatus::kOk);
  EXPECT_FALSE(back.heading_rad.has_value());
  EXPECT_FALSE(back.deviation_rad.has_value());
  expect_near(back.variation_rad, 3.2764, 1e-12);  // decoded as it is, beyond canboat's domain
  EXPECT_EQ(back.reference, kHeadingReferenceNotAvailable);
  const double inf = std::numeric_limits<double>::infinity();
  hal::CanFrame untouched = frame(1, {1, 2, 3, 4, 5, 6, 7, 8});
  f = untouched;
  EXPECT_EQ(encode(VesselHeading{0, kNanValue, 0.0, 0.0, 0}, {}, f), CodecStatus::kNotFinite);
  EXPECT_EQ(encode(VesselHeading{0, inf, 0.0, 0.0, 0}, {}, f), CodecStatus::kNotFinite);
  EXPECT_EQ(encode(VesselHeading{0, 0.0, -inf, 0.0, 0}, {}, f), CodecStatus::kNotFinite);
  EXPECT_EQ(encode(VesselHeading{0, 0.0, 0.0, kNanValue, 0}, {}, f), CodecStatus::kNotFinite);
  EXPECT_EQ(encode(VesselHeading{}, {2, kPgnAttitude, 1, 255}, f), CodecStatus::kWrongPgn);
  EXPECT_EQ(f, untouched);
  EXPECT_EQ(decode(raw.data.data(), 7, back), CodecStatus::kBadLength);
  EXPECT_EQ(decode(nullptr, 8, back), CodecStatus::kBadLength);
}

// canboatjs 3.20: {"SID":2,"COG Reference":"True","COG":3,"SOG":5.25}. B1 = reference 0 |
// reserved bits 2-7, COG 30000 = 0x7530, SOG 525 = 0x020D, B6-7 reserved.
TEST(CanCogSogRapid, ByteExactAsCanboatDecodesIt) {
  hal::CanFrame f;
  ASSERT_EQ(encode(CogSogRapid{2, kHeadingReferenceTrue, 3.0, 5.25}, kSrc23Prio2, f), CodecStatus::kOk);
  EXPECT_EQ(f, frame(0x09F80223, {0x02, 0xFC, 0x30, 0x75, 0x0D, 0x02, 0xFF, 0xFF}));
  CogSogRapid back;
  ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
  EXPECT_EQ(back.sid, 2);
  EXPECT_EQ(back.cog_reference, kHeadingReferenceTrue);
  expect_near(back.cog_rad, 3.0, 1e-12);
  expect_near(back.sog_mps, 5.25, 1e-12);
}

TEST(CanCogSogRapid, LimitsNotAvailableAndRefusals) {
  hal::CanFrame f;
  CogSogRapid back;
  ASSERT_EQ(encode(CogSogRapid{9, kHeadingReferenceMagnetic, 6.2831, 655.32}, {}, f), CodecStatus::kOk);
  EXPECT_EQ(f.data[1], 0xFD);
  EXPECT_EQ(f.data[4], 0xFC);  // 65532 = 0xFFFC, the last usable raw value
  EXPECT_EQ(f.data[5], 0xFF);
  ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
  EXPECT_EQ(back.cog_reference, kHeadingReferenceMagnetic);
  expect_near(back.cog_rad, 6.2831, 1e-12);
  expect_near(back.sog_mps, 655.32, 1e-9);
  ASSERT_EQ(encode(CogSogRapid{9, 0, 0.0, 0.0}, {}, f), CodecStatus::kOk);
  ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
  expect_near(back.cog_rad, 0.0, 0.0);
  expect_near(back.sog_mps, 0.0, 0.0);
  ASSERT_EQ(encode(CogSogRapid{9, 0, 2.0 * std::numbers::pi, 1.0}, {}, f), CodecStatus::kOk);
  EXPECT_EQ(f.data[2], 0x00);  // 2 pi is sent as 0
  EXPECT_EQ(f.data[3], 0x00);
  const hal::CanFrame untouched = frame(1, {1, 2, 3, 4, 5, 6, 7, 8});
  f = untouched;
  EXPECT_EQ(encode(CogSogRapid{0, 0, 6.2832, 1.0}, {}, f), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode(CogSogRapid{0, 0, -1e-4, 1.0}, {}, f), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode(CogSogRapid{0, 0, 1.0, 655.33}, {}, f), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode(CogSogRapid{0, 0, 1.0, -0.01}, {}, f), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode(CogSogRapid{0, 4, 1.0, 1.0}, {}, f), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode(CogSogRapid{0, 0, kNanValue, 1.0}, {}, f), CodecStatus::kNotFinite);
  EXPECT_EQ(encode(CogSogRapid{0, 0, 1.0, std::numeric_limits<double>::infinity()}, {}, f), CodecStatus::kNotFinite);
  EXPECT_EQ(encode(CogSogRapid{}, {2, kPgnVesselHeading, 1, 255}, f), CodecStatus::kWrongPgn);
  EXPECT_EQ(f, untouched);
  ASSERT_EQ(encode(CogSogRapid{}, {}, f), CodecStatus::kOk);
  EXPECT_EQ(f, frame(pack_identifier({6, kPgnCogSogRapid, 254, 255}),
                     {0xFF, 0xFC, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));
  back = CogSogRapid{1, 1, 1.0, 1.0};
  ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
  EXPECT_FALSE(back.cog_rad.has_value());
  EXPECT_FALSE(back.sog_mps.has_value());
  EXPECT_EQ(back.cog_reference, kHeadingReferenceTrue);
  const hal::CanFrame errors = frame(0, {0x00, 0xFF, 0xFE, 0xFF, 0xFD, 0xFF});  // 6 bytes suffice
  ASSERT_EQ(decode(errors.data.data(), errors.length, back), CodecStatus::kOk);
  EXPECT_FALSE(back.cog_rad.has_value());
  EXPECT_FALSE(back.sog_mps.has_value());
  EXPECT_EQ(back.cog_reference, kHeadingReferenceNotAvailable);
  EXPECT_EQ(decode(errors.data.data(), 5, back), CodecStatus::kBadLength);
  EXPECT_EQ(decode(nullptr, 8, back), CodecStatus::kBadLength);
}

// canboatjs 3.20: {"SID":3,"Speed Water Referenced":3.21,"Speed Ground Referenced":3.5,
// "Speed Water Referenced Type":"Doppler","Speed Direction":null}. 321 = 0x0141, 350 = 0x015E.
TEST(CanSpeedWater, ByteExactAsCanboatDecodesIt) {
  hal::CanFrame f;
  ASSERT_EQ(encode(Speed{3, 3.21, 3.5, kWaterReferenceDoppler}, kSrc23Prio2, f), CodecStatus::kOk);
  EXPECT_EQ(f, frame(0x09F50323, {0x03, 0x41, 0x01, 0x5E, 0x01, 0x02, 0xFF, 0xFF}));
  Speed back;
  ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
  EXPECT_EQ(back.sid, 3);
  expect_near(back.water_mps, 3.21, 1e-12);
  expect_near(back.ground_mps, 3.5, 1e-12);
  EXPECT_EQ(back.water_reference_type, kWaterReferenceDoppler);
}

TEST(CanSpeedWater, LimitsNotAvailableAndRefusals) {
  hal::CanFrame f;
  Speed back;
  ASSERT_EQ(encode(Speed{0, 655.32, 0.0, kWaterReferenceElectroMagnetic}, {}, f), CodecStatus::kOk);
  ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
  expect_near(back.water_mps, 655.32, 1e-9);
  expect_near(back.ground_mps, 0.0, 0.0);
  EXPECT_EQ(back.water_reference_type, kWaterReferenceElectroMagnetic);
  ASSERT_EQ(encode(Speed{0, 0.01, 655.32, 255}, {}, f), CodecStatus::kOk);  // a lookup is sent as it is
  ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
  expect_near(back.water_mps, 0.01, 1e-12);
  expect_near(back.ground_mps, 655.32, 1e-9);
  EXPECT_EQ(back.water_reference_type, 255);
  const hal::CanFrame untouched = frame(1, {1, 2, 3, 4, 5, 6, 7, 8});
  f = untouched;
  EXPECT_EQ(encode(Speed{0, 655.33, 0.0, 0}, {}, f), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode(Speed{0, 0.0, 655.33, 0}, {}, f), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode(Speed{0, -0.01, 0.0, 0}, {}, f), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode(Speed{0, 0.0, -0.01, 0}, {}, f), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode(Speed{0, kNanValue, 0.0, 0}, {}, f), CodecStatus::kNotFinite);
  EXPECT_EQ(encode(Speed{0, 0.0, -std::numeric_limits<double>::infinity(), 0}, {}, f), CodecStatus::kNotFinite);
  EXPECT_EQ(encode(Speed{}, {2, kPgnSpeedComponents, 1, 255}, f), CodecStatus::kWrongPgn);
  EXPECT_EQ(f, untouched);
  // Not available: speeds 0xFFFF, paddle wheel (0), speed direction 0xF, reserved bits 1.
  ASSERT_EQ(encode(Speed{}, {}, f), CodecStatus::kOk);
  EXPECT_EQ(f, frame(pack_identifier({6, kPgnSpeedWater, 254, 255}),
                     {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x00, 0xFF, 0xFF}));
  back = Speed{1, 1.0, 1.0, 1};
  ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
  EXPECT_FALSE(back.water_mps.has_value());
  EXPECT_FALSE(back.ground_mps.has_value());
  EXPECT_EQ(back.water_reference_type, kWaterReferencePaddleWheel);
  const hal::CanFrame errors = frame(0, {0x00, 0xFE, 0xFF, 0xFD, 0xFF, 0x01});  // 6 bytes suffice
  ASSERT_EQ(decode(errors.data.data(), errors.length, back), CodecStatus::kOk);
  EXPECT_FALSE(back.water_mps.has_value());
  EXPECT_FALSE(back.ground_mps.has_value());
  EXPECT_EQ(back.water_reference_type, kWaterReferencePitotTube);
  EXPECT_EQ(decode(errors.data.data(), 5, back), CodecStatus::kBadLength);
  EXPECT_EQ(decode(nullptr, 8, back), CodecStatus::kBadLength);
}

}  // namespace
}  // namespace usv::can
