// Command messages: force command (proprietary), 127245 Rudder, 128006 Thruster Control.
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
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ForceCommand round_trip(const ForceCommand& msg) {
  hal::CanFrame f;
  EXPECT_EQ(encode(msg, {}, f), CodecStatus::kOk);
  ForceCommand back;
  EXPECT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
  return back;
}

TEST(CanForceCommand, BitLayout) {
  hal::CanFrame f;
  ASSERT_EQ(encode(ForceCommand{5, 10.0, -1.0, 2.0}, {2, 0, 0x23, 255}, f), CodecStatus::kOk);
  EXPECT_EQ(f.id, 0x08FF1123u);
  // bits after the header: seq 0..5, tau_u 6..19 (2000), tau_p 20..33 (-500), tau_r 34..47 (1000).
  const std::uint64_t word = std::uint64_t{5} | (std::uint64_t{2000} << 6) |
                             (std::uint64_t{(1u << 14) - 500u} << 20) | (std::uint64_t{1000} << 34);
  hal::CanFrame want = frame(0x08FF1123, {0xFC, 0x9F, 0, 0, 0, 0, 0, 0});
  for (int i = 0; i < 6; ++i) want.data[2 + i] = static_cast<std::uint8_t>(word >> (8 * i));
  EXPECT_EQ(f, want);
}

TEST(CanForceCommand, LimitsOfEveryField) {
  const ForceCommand hi = round_trip({63, 81.9, 16.376, 16.376});
  EXPECT_EQ(hi.sequence, 63);
  expect_near(hi.tau_u_n, 81.9, 1e-12);
  expect_near(hi.tau_p_nm, 16.376, 1e-12);
  expect_near(hi.tau_r_nm, 16.376, 1e-12);
  const ForceCommand lo = round_trip({0, 0.0, -16.384, -16.384});
  expect_near(lo.tau_u_n, 0.0, 1e-12);
  expect_near(lo.tau_p_nm, -16.384, 1e-12);
  expect_near(lo.tau_r_nm, -16.384, 1e-12);
  const ForceCommand use = round_trip({1, 50.0, -10.0, 10.0});
  expect_near(use.tau_u_n, 50.0, 1e-12);
  expect_near(use.tau_p_nm, -10.0, 1e-12);
  expect_near(use.tau_r_nm, 10.0, 1e-12);
  EXPECT_EQ(round_trip({64 + 7, 1.0, 0.0, 0.0}).sequence, 7);  // 6-bit rolling counter

  hal::CanFrame f;
  EXPECT_EQ(encode(ForceCommand{0, 81.905, 0.0, 0.0}, {}, f), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode(ForceCommand{0, -0.005, 0.0, 0.0}, {}, f), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode(ForceCommand{0, 0.0, 16.378, 0.0}, {}, f), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode(ForceCommand{0, 0.0, -16.386, 0.0}, {}, f), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode(ForceCommand{0, 0.0, 0.0, 16.378}, {}, f), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode(ForceCommand{0, 0.0, 0.0, -16.386}, {}, f), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode(ForceCommand{0, kNaN, 0.0, 0.0}, {}, f), CodecStatus::kNotFinite);
  EXPECT_EQ(encode(ForceCommand{0, 0.0, 0.0, -std::numeric_limits<double>::infinity()}, {}, f),
            CodecStatus::kNotFinite);
}

TEST(CanForceCommand, NotAvailableAndHeader) {
  const ForceCommand na = round_trip({3, std::nullopt, std::nullopt, std::nullopt});
  EXPECT_FALSE(na.tau_u_n.has_value());
  EXPECT_FALSE(na.tau_p_nm.has_value());
  EXPECT_FALSE(na.tau_r_nm.has_value());
  const std::uint8_t other[8] = {0x99, 0x9F, 0, 0, 0, 0, 0, 0};
  ForceCommand back;
  EXPECT_EQ(decode(other, 8, back), CodecStatus::kBadHeader);
  EXPECT_EQ(decode(other, 7, back), CodecStatus::kBadLength);
}

TEST(CanRudder, ByteExact) {
  hal::CanFrame f;
  ASSERT_EQ(encode(RudderOrder{0, 0, 0.1, -0.05}, {2, 0, 0x23, 255}, f), CodecStatus::kOk);
  EXPECT_EQ(f, frame(0x09F10D23, {0x00, 0xF8, 0xE8, 0x03, 0x0C, 0xFE, 0xFF, 0xFF}));
  RudderOrder back;
  ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
  EXPECT_EQ(back.instance, 0);
  EXPECT_EQ(back.direction_order, 0);
  expect_near(back.angle_order_rad, 0.1, 1e-12);
  expect_near(back.position_rad, -0.05, 1e-12);
}

TEST(CanRudder, Limits) {
  hal::CanFrame f;
  RudderOrder back;
  ASSERT_EQ(encode(RudderOrder{3, 7, 3.2764, -3.2768}, {}, f), CodecStatus::kOk);
  ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
  EXPECT_EQ(back.instance, 3);
  EXPECT_EQ(back.direction_order, 7);
  expect_near(back.angle_order_rad, 3.2764, 1e-12);
  expect_near(back.position_rad, -3.2768, 1e-12);
  EXPECT_EQ(encode(RudderOrder{0, 8, 0.0, 0.0}, {}, f), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode(RudderOrder{0, 0, 3.2765, 0.0}, {}, f), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode(RudderOrder{0, 0, 0.0, -3.2769}, {}, f), CodecStatus::kOutOfRange);
  EXPECT_EQ(encode(RudderOrder{0, 0, kNaN, 0.0}, {}, f), CodecStatus::kNotFinite);
  ASSERT_EQ(encode(RudderOrder{}, {}, f), CodecStatus::kOk);
  ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
  EXPECT_FALSE(back.angle_order_rad.has_value());
  EXPECT_FALSE(back.position_rad.has_value());
}

TEST(CanThruster, ByteExact) {
  ThrusterControl msg;
  msg.sid = 1;
  msg.identifier = 0;
  msg.direction = 1;
  msg.power_enable = true;
  msg.speed_percent = 50.0;
  msg.command_timeout_s = 0.1;
  msg.azimuth_rad = 1.5708;
  hal::CanFrame f;
  ASSERT_EQ(encode(msg, {2, 0, 0x23, 255}, f), CodecStatus::kOk);
  EXPECT_EQ(f, frame(0x09F40623, {0x01, 0x00, 0x11, 0x32, 0x00, 0x14, 0x5C, 0x3D}));  // 0.1 s = raw 20
  ThrusterControl back;
  ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
  EXPECT_EQ(back.direction, 1);
  EXPECT_TRUE(back.power_enable);
  EXPECT_FALSE(back.retract);
  expect_near(back.speed_percent, 50.0, 1e-12);
  expect_near(back.command_timeout_s, 0.1, 1e-12);
  expect_near(back.azimuth_rad, 1.5708, 1e-12);
}

TEST(CanThruster, Limits) {
  ThrusterControl msg;
  msg.direction = 15;
  msg.retract = true;
  msg.events = 0xA5;
  msg.speed_percent = 100.0;
  msg.command_timeout_s = 1.26;
  msg.azimuth_rad = 6.5532;
  hal::CanFrame f;
  ThrusterControl back;
  ASSERT_EQ(encode(msg, {}, f), CodecStatus::kOk);
  ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
  EXPECT_EQ(back.direction, 15);
  EXPECT_TRUE(back.retract);
  EXPECT_FALSE(back.power_enable);
  EXPECT_EQ(back.events, 0xA5);
  expect_near(back.speed_percent, 100.0, 1e-12);
  expect_near(back.command_timeout_s, 1.26, 1e-12);
  expect_near(back.azimuth_rad, 6.5532, 1e-12);
  msg.speed_percent = 0.0;
  msg.command_timeout_s = 0.0;
  msg.azimuth_rad = 0.0;
  ASSERT_EQ(encode(msg, {}, f), CodecStatus::kOk);

  ThrusterControl bad = msg;
  bad.direction = 16;
  EXPECT_EQ(encode(bad, {}, f), CodecStatus::kOutOfRange);
  bad = msg;
  bad.speed_percent = 100.5;
  EXPECT_EQ(encode(bad, {}, f), CodecStatus::kOutOfRange);
  bad.speed_percent = -0.5;
  EXPECT_EQ(encode(bad, {}, f), CodecStatus::kOutOfRange);
  bad = msg;
  bad.command_timeout_s = 1.265;
  EXPECT_EQ(encode(bad, {}, f), CodecStatus::kOutOfRange);
  bad = msg;
  bad.azimuth_rad = 6.5533;
  EXPECT_EQ(encode(bad, {}, f), CodecStatus::kOutOfRange);
  bad.azimuth_rad = -0.0001;
  EXPECT_EQ(encode(bad, {}, f), CodecStatus::kOutOfRange);
  bad.azimuth_rad = kNaN;
  EXPECT_EQ(encode(bad, {}, f), CodecStatus::kNotFinite);

  ASSERT_EQ(encode(ThrusterControl{}, {}, f), CodecStatus::kOk);
  ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
  EXPECT_FALSE(back.speed_percent.has_value());
  EXPECT_FALSE(back.command_timeout_s.has_value());
  EXPECT_FALSE(back.azimuth_rad.has_value());
}

// Issue 16: canboat reads 128006's command timeout at 0.005 s per bit (canboat.json "Command
// Timeout": Resolution 0.005, RangeMax 1.26); so must we.
TEST(CanThruster, CommandTimeoutIsFiveMillisecondsPerBit) {
  ThrusterControl msg;
  msg.command_timeout_s = 0.5;
  hal::CanFrame f;
  ASSERT_EQ(encode(msg, {}, f), CodecStatus::kOk);
  EXPECT_EQ(f.data[5], 0x64);  // 0.5 s / 0.005 s = raw 100

  // The issue's frame, built to our layout: canboat (canboatjs 3.20) decodes 0.500 s.
  const hal::CanFrame issue = frame(0x09F40610, {0x07, 0x00, 0x11, 0x40, 0x00, 0x64, 0x98, 0x3A});
  ThrusterControl back;
  ASSERT_EQ(decode(issue.data.data(), issue.length, back), CodecStatus::kOk);
  EXPECT_EQ(back.sid, 7);
  EXPECT_EQ(back.direction, 1);
  EXPECT_TRUE(back.power_enable);
  expect_near(back.speed_percent, 64.0, 1e-12);
  expect_near(back.command_timeout_s, 0.5, 1e-12);
  expect_near(back.azimuth_rad, 1.5, 1e-12);
  ASSERT_EQ(encode(back, {2, 0, 0x10, 255}, f), CodecStatus::kOk);
  EXPECT_EQ(f, issue);  // and it re-encodes byte for byte

  // Rounded to the nearest 5 ms, both ends of the usable raw range 0..252.
  const struct {
    double timeout_s;
    std::uint8_t raw;
  } steps[] = {{0.0, 0}, {0.005, 1}, {0.0124, 2}, {0.0126, 3}, {0.1, 20}, {0.35, 70}, {1.0, 200}, {1.2624, 252},
               {1.26, 252}};
  for (const auto& s : steps) {
    msg.command_timeout_s = s.timeout_s;
    ASSERT_EQ(encode(msg, {}, f), CodecStatus::kOk) << s.timeout_s;
    EXPECT_EQ(f.data[5], s.raw) << s.timeout_s;
    ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
    expect_near(back.command_timeout_s, s.raw * 0.005, 1e-12);
  }
}

TEST(CanThruster, CommandTimeoutOutOfRangeIsRefusedNotClamped) {
  ThrusterControl msg;
  hal::CanFrame f = frame(0x1, {1, 2, 3, 4, 5, 6, 7, 8});
  const hal::CanFrame untouched = f;
  // 1.2626 s rounds to raw 253 (reserved), 1.5 s is raw 300; -0.003 s rounds to raw -1.
  for (double t : {1.2626, 1.265, 1.5, 2.0, 255 * 0.005, -0.003, -1.0}) {
    msg.command_timeout_s = t;
    EXPECT_EQ(encode(msg, {}, f), CodecStatus::kOutOfRange) << t;
    EXPECT_EQ(f, untouched) << t;  // no frame written, so no clamped 1.26 s on the bus
  }
  msg.command_timeout_s = kNaN;
  EXPECT_EQ(encode(msg, {}, f), CodecStatus::kNotFinite);
  msg.command_timeout_s = std::numeric_limits<double>::infinity();
  EXPECT_EQ(encode(msg, {}, f), CodecStatus::kNotFinite);
  EXPECT_EQ(f, untouched);
  // Not available, error and reserved (raw 255, 254, 253) decode to nullopt; encoding nullopt is 255.
  msg.command_timeout_s = std::nullopt;
  ASSERT_EQ(encode(msg, {}, f), CodecStatus::kOk);
  EXPECT_EQ(f.data[5], 0xFF);
  for (std::uint8_t raw : {0xFD, 0xFE, 0xFF}) {
    f.data[5] = raw;
    ThrusterControl back;
    ASSERT_EQ(decode(f.data.data(), f.length, back), CodecStatus::kOk);
    EXPECT_FALSE(back.command_timeout_s.has_value()) << int{raw};
  }
  EXPECT_DOUBLE_EQ(kThrusterTimeoutResolutionS, 0.005);
  EXPECT_DOUBLE_EQ(kThrusterTimeoutMaxS, 1.26);
}

}  // namespace
}  // namespace usv::can
