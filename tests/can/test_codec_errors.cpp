// Refusals of the codec a receiver relies on: short or missing payloads, wrong headers and PGNs,
// values no raw integer can hold, reserved raw values where a number is required, names of
// values outside the enumerations. Every failing call must leave its output untouched.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <limits>

#include "can/codec.hpp"
#include "can/pgn.hpp"
#include "trajectory_fixture.hpp"

namespace usv::can {
namespace {

// Encodes msg into one frame; the test fails if the encoder refuses it.
template <class Msg>
hal::CanFrame encoded(const Msg& msg) {
  hal::CanFrame f;
  EXPECT_EQ(encode(msg, Identifier{}, f), CodecStatus::kOk);
  return f;
}

// A decoder given no payload, or one byte less than it needs, returns kBadLength and leaves
// `out` as it was (compared through the sentinel field `probe`).
template <class Msg, class Probe>
void expect_short_payload_refused(const hal::CanFrame& good, std::size_t needed, Msg sentinel, Probe probe) {
  Msg out = sentinel;
  EXPECT_EQ(decode(nullptr, 8, out), CodecStatus::kBadLength);
  EXPECT_EQ(probe(out), probe(sentinel));
  EXPECT_EQ(decode(good.data.data(), needed - 1, out), CodecStatus::kBadLength);
  EXPECT_EQ(probe(out), probe(sentinel));
  // Exactly `needed` bytes are enough.
  EXPECT_EQ(decode(good.data.data(), needed, out), CodecStatus::kOk);
}

TEST(CanCodecErrors, EverySingleFrameDecoderRefusesAMissingOrShortPayload) {
  {
    PositionRapid m;
    m.latitude_deg = 45.0;
    m.longitude_deg = 7.0;
    PositionRapid s;
    s.latitude_deg = -1.0;
    expect_short_payload_refused(encoded(m), 8, s, [](const PositionRapid& o) { return o.latitude_deg; });
  }
  {
    Attitude m;
    m.sid = 3;
    m.yaw_rad = 1.0;
    Attitude s;
    s.sid = 77;
    expect_short_payload_refused(encoded(m), 7, s, [](const Attitude& o) { return o.sid; });
  }
  {
    RateOfTurn m;
    m.sid = 4;
    m.rate_radps = 0.1;
    RateOfTurn s;
    s.sid = 77;
    expect_short_payload_refused(encoded(m), 5, s, [](const RateOfTurn& o) { return o.sid; });
  }
  {
    RollRate m;
    m.sid = 5;
    m.roll_rate_radps = -0.2;
    RollRate s;
    s.sid = 77;
    expect_short_payload_refused(encoded(m), 7, s, [](const RollRate& o) { return o.sid; });
  }
  {
    ForceCommand m;
    m.sequence = 9;
    m.tau_u_n = 10.0;
    ForceCommand s;
    s.sequence = 60;
    expect_short_payload_refused(encoded(m), 8, s, [](const ForceCommand& o) { return o.sequence; });
  }
  {
    RudderOrder m;
    m.instance = 1;
    m.angle_order_rad = 0.3;
    RudderOrder s;
    s.instance = 77;
    expect_short_payload_refused(encoded(m), 6, s, [](const RudderOrder& o) { return o.instance; });
  }
  {
    ThrusterControl m;
    m.identifier = 2;
    m.speed_percent = 50.0;
    ThrusterControl s;
    s.identifier = 77;
    expect_short_payload_refused(encoded(m), 8, s, [](const ThrusterControl& o) { return o.identifier; });
  }
  {
    ControllerStatus m;
    m.mode = ControllerMode::kTracking;
    m.solver_iterations = 12;
    ControllerStatus s;
    s.solver_iterations = 200;
    expect_short_payload_refused(encoded(m), 8, s, [](const ControllerStatus& o) { return o.solver_iterations; });
  }
  {
    VesselHeading m;
    m.sid = 6;
    m.heading_rad = 1.0;
    VesselHeading s;
    s.sid = 77;
    expect_short_payload_refused(encoded(m), 8, s, [](const VesselHeading& o) { return o.sid; });
  }
  {
    CogSogRapid m;
    m.sid = 7;
    m.sog_mps = 2.0;
    CogSogRapid s;
    s.sid = 77;
    expect_short_payload_refused(encoded(m), 6, s, [](const CogSogRapid& o) { return o.sid; });
  }
  {
    Speed m;
    m.sid = 8;
    m.water_mps = 2.0;
    Speed s;
    s.sid = 77;
    expect_short_payload_refused(encoded(m), 6, s, [](const Speed& o) { return o.sid; });
  }
}

TEST(CanCodecErrors, FastPacketDecodersRefuseAMissingOrShortPayload) {
  SpeedComponents m;
  m.water_longitudinal_mps = 1.5;
  std::uint8_t payload[kFastPacketMaxBytes];
  std::size_t length = 0;
  ASSERT_EQ(encode_payload(m, payload, length), CodecStatus::kOk);
  ASSERT_EQ(length, 12u);
  SpeedComponents out;
  out.stern_ground_mps = -9.0;
  EXPECT_EQ(decode(nullptr, 12, out), CodecStatus::kBadLength);
  EXPECT_EQ(decode(payload, 11, out), CodecStatus::kBadLength);
  EXPECT_EQ(out.stern_ground_mps, -9.0);

  LeaderTrajectory t;
  t.time_ms = 42;
  EXPECT_EQ(decode(nullptr, 9, t), CodecStatus::kBadLength);
  EXPECT_EQ(decode(payload, 8, t), CodecStatus::kBadLength);
  EXPECT_EQ(t.time_ms, 42u);

  GnssPositionData g;
  g.sid = 42;
  EXPECT_EQ(decode(nullptr, kGnssPositionFixedBytes, g), CodecStatus::kBadLength);
  EXPECT_EQ(decode(payload, kGnssPositionFixedBytes - 1, g), CodecStatus::kBadLength);
  EXPECT_EQ(g.sid, 42);
}

TEST(CanCodecErrors, ProprietaryDecodersCheckTheManufacturerHeader) {
  RollRate rr;
  rr.roll_rate_radps = 0.1;
  ForceCommand fc;
  fc.tau_u_n = 1.0;
  ControllerStatus cs;
  for (int which = 0; which < 3; ++which) {
    hal::CanFrame f = which == 0 ? encoded(rr) : which == 1 ? encoded(fc) : encoded(cs);
    ASSERT_EQ(f.data[0], 0xFC);
    ASSERT_EQ(f.data[1], 0x9F);
    for (int byte = 0; byte < 2; ++byte) {
      hal::CanFrame bad = f;
      bad.data[static_cast<std::size_t>(byte)] ^= 0x01;  // another manufacturer or industry
      RollRate rr_out;
      ForceCommand fc_out;
      ControllerStatus cs_out;
      cs_out.solver_status = 99;
      const CodecStatus s = which == 0   ? decode(bad.data.data(), bad.length, rr_out)
                            : which == 1 ? decode(bad.data.data(), bad.length, fc_out)
                                         : decode(bad.data.data(), bad.length, cs_out);
      EXPECT_EQ(s, CodecStatus::kBadHeader) << which << " " << byte;
      EXPECT_FALSE(rr_out.roll_rate_radps.has_value());
      EXPECT_FALSE(fc_out.tau_u_n.has_value());
      EXPECT_EQ(cs_out.solver_status, 99);
    }
  }
}

TEST(CanCodecErrors, HugeFiniteValuesAreOutOfRangeNeverClampedOrWrapped) {
  // Far beyond any raw integer (value / resolution above 4e18, where llround is undefined) and
  // just beyond the 14-bit field: both kOutOfRange, the frame untouched.
  for (double tau : {1e300, -1e300, 1e30, 16.378, -16.386}) {
    ForceCommand m;
    m.tau_p_nm = tau;
    hal::CanFrame f;
    f.length = 3;
    EXPECT_EQ(encode(m, Identifier{}, f), CodecStatus::kOutOfRange) << tau;
    EXPECT_EQ(f.length, 3);
  }
  RateOfTurn r;
  r.rate_radps = std::numeric_limits<double>::max();
  hal::CanFrame f;
  EXPECT_EQ(encode(r, Identifier{}, f), CodecStatus::kOutOfRange);
}

TEST(CanCodecErrors, FastPacketEncodersRefuseAnotherPgnAndTooManyPoints) {
  FastPacketFrames frames;
  SpeedComponents speed;
  speed.water_longitudinal_mps = 1.0;
  EXPECT_EQ(encode(speed, {2, kPgnAttitude, 1, 255}, 0, frames), CodecStatus::kWrongPgn);
  EXPECT_EQ(frames.count, 0);
  EXPECT_EQ(encode(speed, {2, kPgnSpeedComponents, 1, 255}, 8, frames), CodecStatus::kOutOfRange);  // sequence
  EXPECT_EQ(frames.count, 0);
  ASSERT_EQ(encode(speed, {2, kPgnSpeedComponents, 1, 255}, 7, frames), CodecStatus::kOk);
  EXPECT_EQ(frames.count, 2);  // 12 bytes: 6 in frame 0, 6 in frame 1

  LeaderTrajectory t = test::make_trajectory(11);
  FastPacketFrames tf;
  EXPECT_EQ(encode(t, {3, kPgnLeaderTrajectory + 1, 0x30, 255}, 0, tf), CodecStatus::kWrongPgn);
  t.count = kTrajectoryMaxPoints + 1;
  EXPECT_EQ(encode(t, {3, kPgnLeaderTrajectory, 0x30, 255}, 0, tf), CodecStatus::kOutOfRange);
  EXPECT_EQ(tf.count, 0);
  t.count = kTrajectoryMaxPoints;
  ASSERT_EQ(encode(t, {3, 0, 0x30, 255}, 0, tf), CodecStatus::kOk);
  EXPECT_EQ(tf.count, fast_packet_frame_count(trajectory_payload_bytes(kTrajectoryMaxPoints)));
}

TEST(CanCodecErrors, TrajectoryOffsetsBeyondTheSixteenBitRangeAreRefused) {
  // Point 1 is sent as a 16-bit offset from point 0 in millimetres: -32.768 .. 32.764 m.
  for (double dx : {32.765, 40.0, -32.769, -40.0}) {
    for (int axis = 0; axis < 2; ++axis) {
      LeaderTrajectory t;
      t.count = 2;
      t.points[0].x_m = 100.0;
      t.points[0].y_m = -50.0;
      t.points[1] = t.points[0];
      (axis == 0 ? t.points[1].x_m : t.points[1].y_m) += dx;
      std::uint8_t payload[kFastPacketMaxBytes];
      payload[0] = 0xAB;
      std::size_t length = 77;
      EXPECT_EQ(encode_payload(t, payload, length), CodecStatus::kOutOfRange) << dx << " " << axis;
      EXPECT_EQ(length, 77u);
      EXPECT_EQ(payload[0], 0xAB);
    }
  }
}

// Writes a little-endian value of `bytes` bytes at payload[at].
void put_le(std::uint8_t* payload, std::size_t at, std::uint32_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) payload[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(value >> (8 * i));
}

TEST(CanCodecErrors, TrajectoryDecoderRefusesReservedValuesInEveryRequiredField) {
  // Layout (docs/can.md): 9 header bytes; point 0 = x, y (int32 mm) at 9, 13, then vx, vy, ax,
  // ay (int16), heading (uint16), heading rate, heading acceleration (int16) at 17..29; point 1 =
  // dx, dy (int16 mm) at 31, 33, then its dynamics at 35.
  const LeaderTrajectory t = test::make_trajectory(5);
  std::uint8_t good[kFastPacketMaxBytes];
  std::size_t length = 0;
  ASSERT_EQ(encode_payload(t, good, length), CodecStatus::kOk);
  struct Field {
    std::size_t at;
    int bytes;
    std::uint32_t reserved;  // the not-available raw value, or another of the top three
    const char* name;
  };
  const Field fields[] = {
      {9, 4, 0x7FFFFFFFu, "x0 not available"}, {9, 4, 0x7FFFFFFDu, "x0 reserved"},
      {13, 4, 0x7FFFFFFFu, "y0 not available"}, {25, 2, 0xFFFFu, "heading0 not available"},
      {25, 2, 0xFFFDu, "heading0 reserved"},    {27, 2, 0x7FFFu, "heading rate0 not available"},
      {29, 2, 0x7FFEu, "heading accel0 error"}, {31, 2, 0x7FFFu, "dx1 not available"},
      {31, 2, 0x7FFDu, "dx1 reserved"},         {33, 2, 0x7FFFu, "dy1 not available"},
      {35, 2, 0x7FFFu, "vx1 not available"},    {39 + 6, 2, 0x7FFFu, "heading rate1 not available"},
  };
  for (const Field& field : fields) {
    std::uint8_t payload[kFastPacketMaxBytes];
    for (std::size_t i = 0; i < length; ++i) payload[i] = good[i];
    put_le(payload, field.at, field.reserved, field.bytes);
    LeaderTrajectory out;
    out.time_ms = 42;
    EXPECT_EQ(decode(payload, length, out), CodecStatus::kOutOfRange) << field.name;
    EXPECT_EQ(out.time_ms, 42u) << field.name;
  }
  // The largest usable offsets decode to point 0 + offset, exactly in millimetres.
  std::uint8_t payload[kFastPacketMaxBytes];
  for (std::size_t i = 0; i < length; ++i) payload[i] = good[i];
  put_le(payload, 31, 0x7FFCu, 2);  // +32.764 m
  put_le(payload, 33, 0x8000u, 2);  // -32.768 m
  LeaderTrajectory out;
  ASSERT_EQ(decode(payload, length, out), CodecStatus::kOk);
  EXPECT_NEAR(out.points[1].x_m - out.points[0].x_m, 32.764, 1e-9);
  EXPECT_NEAR(out.points[1].y_m - out.points[0].y_m, -32.768, 1e-9);
}

TEST(CanCodecErrors, ProprietaryFastPacketRangesAreFastPacket) {
  EXPECT_TRUE(is_fast_packet(0x1EF00u));  // addressed proprietary fast-packet
  EXPECT_TRUE(is_fast_packet(0x1FF00u));
  EXPECT_TRUE(is_fast_packet(0x1FFFFu));
  EXPECT_FALSE(is_fast_packet(0x1FEFFu));
  EXPECT_FALSE(is_fast_packet(0x20000u));
  EXPECT_FALSE(is_fast_packet(0x1EF01u));
  EXPECT_FALSE(is_fast_packet(0xEF00u));  // addressed proprietary single frame
  EXPECT_EQ(default_priority(0x1FF42u), 6);  // not on our bus: the default
  EXPECT_EQ(default_priority(kPgnPositionRapid), 2);
  EXPECT_EQ(default_priority(kPgnRudder), 2);
}

TEST(CanCodecErrors, NamesOfValuesOutsideTheEnumerationsAreUnknown) {
  // A corrupted byte in telemetry must still print, never a null pointer.
  EXPECT_STREQ(to_string(static_cast<CodecStatus>(200)), "unknown");
  EXPECT_STREQ(to_string(static_cast<ControllerMode>(4)), "unknown");
  EXPECT_STREQ(to_string(static_cast<FailsafeReason>(kFailsafeReasonCount)), "unknown");
  EXPECT_STREQ(to_string(CodecStatus::kSequenceError), "sequence_error");
  EXPECT_STREQ(to_string(ControllerMode::kFailsafe), "failsafe");
  EXPECT_STREQ(to_string(FailsafeReason::kBusDown), "bus_down");
}

}  // namespace
}  // namespace usv::can
