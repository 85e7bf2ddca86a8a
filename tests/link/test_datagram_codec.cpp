// The datagram layout of docs/link.md ("Datagrams"): byte offsets, sizes, quantization, every
// encoder refusal and every decode status.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "link/datagram.hpp"
#include "link_test_support.hpp"

namespace usv::link::test {
namespace codec_tests {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Half a resolution step plus the rounding of the decoded double.
constexpr double kHalfMilli = 0.5e-3 + 1e-9;
constexpr double kHalfHeading = 0.5e-4 + 1e-12;
constexpr double kHalfHeadingRate = 0.5 / 5000.0 + 1e-12;

// Angular distance in [0, pi].
double angle_error(double a, double b) {
  double d = std::fmod(std::fabs(a - b), kTwoPi);
  return d > std::numbers::pi ? kTwoPi - d : d;
}

Bytes encode(const LeaderTrajectory& t) {
  Bytes out(trajectory_payload_bytes(kTrajectoryMaxPoints));
  std::size_t n = 0;
  EXPECT_EQ(encode_payload(t, out.data(), out.size(), n), EncodeStatus::kOk);
  out.resize(n);
  return out;
}
Bytes encode(const StateBeacon& b) {
  Bytes out(beacon_payload_bytes(kBeaconMaxPoints));
  std::size_t n = 0;
  EXPECT_EQ(encode_payload(b, out.data(), out.size(), n), EncodeStatus::kOk);
  out.resize(n);
  return out;
}

TEST(LinkDatagram, SizesAreTheDocumentedOnesAndFitTheTransport) {
  EXPECT_EQ(kHeaderBytes, 26u);
  EXPECT_EQ(kTagBytes, 16u);
  EXPECT_EQ(trajectory_payload_bytes(0), 10u);
  EXPECT_EQ(trajectory_payload_bytes(11), 252u);
  EXPECT_EQ(beacon_payload_bytes(0), 18u);
  EXPECT_EQ(beacon_payload_bytes(21), 186u);
  EXPECT_EQ(datagram_bytes(trajectory_payload_bytes(11)), 294u);
  EXPECT_EQ(datagram_bytes(beacon_payload_bytes(21)), 228u);
  EXPECT_LE(kMaxTrajectoryDatagramBytes, kMaxDatagramBytes);
  EXPECT_EQ(kMaxDatagramBytes, 512u);
}

TEST(LinkDatagram, HeaderBytesAreAtTheDocumentedOffsetsLittleEndian) {
  DatagramHeader h;
  h.type = MessageType::kLeaderTrajectory;
  h.fleet_id = 0x1234;
  h.sender_id = 5;
  h.sequence = 0x0102030405060708ull;
  h.send_time_ns = -2;  // two's complement, little-endian
  h.payload_bytes = 0x00FC;
  std::array<std::uint8_t, kHeaderBytes> b{};
  write_header(h, b.data());
  const std::array<std::uint8_t, kHeaderBytes> expected = {
      0x55, 0x4C, 0x01, 0x01, 0x34, 0x12, 0x05, 0x00,                          // magic, version, type, fleet, sender, reserved
      0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02, 0x01,                          // sequence
      0xFE, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF,                          // send time
      0xFC, 0x00};                                                             // payload bytes
  EXPECT_EQ(b, expected);
}

TEST(LinkDatagram, TrajectoryFieldsAreAtTheDocumentedOffsets) {
  LeaderTrajectory t;
  t.time_s = 1.5;  // 0x3FF8000000000000
  t.stride_steps = 3;
  t.count = 1;
  t.points[0] = {-1.0, 2.5, 0.25, -0.5, 1.0, -2.0, 1.0, -0.5, 0.75};
  const Bytes p = encode(t);
  ASSERT_EQ(p.size(), 32u);
  const Bytes expected = {0, 0, 0, 0, 0, 0, 0xF8, 0x3F, 3, 1,
                          0x18, 0xFC, 0xFF, 0xFF,  // x -1000 mm
                          0xC4, 0x09, 0x00, 0x00,  // y 2500 mm
                          0xFA, 0x00,              // vx 250 mm/s
                          0x0C, 0xFE,              // vy -500
                          0xE8, 0x03,              // ax 1000 mm/s^2
                          0x30, 0xF8,              // ay -2000
                          0x10, 0x27,              // heading 10000 x 1e-4 rad
                          0x3C, 0xF6,              // heading rate -2500 x 2e-4 rad/s
                          0xEE, 0x02};             // heading accel 750 x 1e-3 rad/s^2
  EXPECT_EQ(p, expected);
}

TEST(LinkDatagram, BeaconFieldsAreAtTheDocumentedOffsets) {
  StateBeacon b;
  b.x_m = 1.0;
  b.y_m = -1.0;
  b.vx_mps = 0.5;
  b.vy_mps = -0.001;
  b.heading_rad = 0.0001;
  b.mode = VesselMode::kFailsafe;
  b.stride_s = 0.25;
  b.count = 1;
  b.points[0] = {2.0, -3.0};
  const Bytes p = encode(b);
  const Bytes expected = {0xE8, 0x03, 0, 0, 0x18, 0xFC, 0xFF, 0xFF,  // x, y
                          0xF4, 0x01, 0xFF, 0xFF,                    // vx 500, vy -1
                          0x01, 0x00,                                // heading 1
                          0x01, 0x01,                                // mode failsafe, count 1
                          0xFA, 0x00,                                // stride 250 ms
                          0xD0, 0x07, 0, 0, 0x48, 0xF4, 0xFF, 0xFF}; // point 0: 2000, -3000 mm
  EXPECT_EQ(p, expected);
}

TEST(LinkDatagram, VesselModeValuesArePinned) {
  EXPECT_EQ(static_cast<int>(VesselMode::kTracking), 0);
  EXPECT_EQ(static_cast<int>(VesselMode::kFailsafe), 1);
  EXPECT_EQ(static_cast<int>(VesselMode::kDegraded), 2);
  EXPECT_EQ(static_cast<int>(MessageType::kLeaderTrajectory), 1);
  EXPECT_EQ(static_cast<int>(MessageType::kStateBeacon), 2);
}

TEST(LinkDatagram, TrajectoryRoundTripIsWithinTheQuantization) {
  std::mt19937_64 rng(18);
  std::uniform_real_distribution<double> pos(-20000.0, 20000.0), vel(-10.0, 10.0), acc(-30.0, 30.0),
      heading(-10.0, 10.0), rate(-6.5, 6.5), haccel(-32.0, 32.0), time(0.0, 86400.0);
  for (int trial = 0; trial < 200; ++trial) {
    LeaderTrajectory t;
    t.time_s = time(rng);
    t.stride_steps = 1 + trial % 255;
    t.count = trial % (kTrajectoryMaxPoints + 1);
    for (int i = 0; i < t.count; ++i) {
      t.points[static_cast<std::size_t>(i)] = {pos(rng), pos(rng),  vel(rng),     vel(rng),   acc(rng),
                                               acc(rng), heading(rng), rate(rng), haccel(rng)};
    }
    const Bytes p = encode(t);
    ASSERT_EQ(p.size(), trajectory_payload_bytes(t.count));
    LeaderTrajectory d;
    ASSERT_EQ(decode_payload(p.data(), p.size(), d), DecodeStatus::kOk);
    EXPECT_EQ(d.time_s, t.time_s);  // binary64: exact
    EXPECT_EQ(d.stride_steps, t.stride_steps);
    EXPECT_EQ(d.count, t.count);
    for (int i = 0; i < t.count; ++i) {
      const TrajectoryPoint& a = t.points[static_cast<std::size_t>(i)];
      const TrajectoryPoint& b = d.points[static_cast<std::size_t>(i)];
      EXPECT_LE(std::fabs(a.x_m - b.x_m), kHalfMilli);
      EXPECT_LE(std::fabs(a.y_m - b.y_m), kHalfMilli);
      EXPECT_LE(std::fabs(a.vx_mps - b.vx_mps), kHalfMilli);
      EXPECT_LE(std::fabs(a.vy_mps - b.vy_mps), kHalfMilli);
      EXPECT_LE(std::fabs(a.ax_mps2 - b.ax_mps2), kHalfMilli);
      EXPECT_LE(std::fabs(a.ay_mps2 - b.ay_mps2), kHalfMilli);
      EXPECT_LE(angle_error(a.heading_rad, b.heading_rad), kHalfHeading);
      EXPECT_GE(b.heading_rad, 0.0);
      EXPECT_LT(b.heading_rad, kTwoPi);
      EXPECT_LE(std::fabs(a.heading_rate_radps - b.heading_rate_radps), kHalfHeadingRate);
      EXPECT_LE(std::fabs(a.heading_accel_radps2 - b.heading_accel_radps2), kHalfMilli);
    }
    // Decoded values are on the grid: encoding them again gives the same bytes.
    EXPECT_EQ(encode(d), p);
  }
}

TEST(LinkDatagram, BeaconRoundTripIsWithinTheQuantization) {
  std::mt19937_64 rng(1818);
  std::uniform_real_distribution<double> pos(-20000.0, 20000.0), vel(-10.0, 10.0), heading(-10.0, 10.0),
      stride(0.001, 65.0);
  for (int trial = 0; trial < 200; ++trial) {
    StateBeacon b;
    b.x_m = pos(rng);
    b.y_m = pos(rng);
    b.vx_mps = vel(rng);
    b.vy_mps = vel(rng);
    b.heading_rad = heading(rng);
    b.mode = static_cast<VesselMode>(trial % 3);
    b.stride_s = stride(rng);
    b.count = trial % (kBeaconMaxPoints + 1);
    for (int i = 0; i < b.count; ++i) b.points[static_cast<std::size_t>(i)] = {pos(rng), pos(rng)};
    const Bytes p = encode(b);
    ASSERT_EQ(p.size(), beacon_payload_bytes(b.count));
    StateBeacon d;
    ASSERT_EQ(decode_payload(p.data(), p.size(), d), DecodeStatus::kOk);
    EXPECT_LE(std::fabs(b.x_m - d.x_m), kHalfMilli);
    EXPECT_LE(std::fabs(b.y_m - d.y_m), kHalfMilli);
    EXPECT_LE(std::fabs(b.vx_mps - d.vx_mps), kHalfMilli);
    EXPECT_LE(std::fabs(b.vy_mps - d.vy_mps), kHalfMilli);
    EXPECT_LE(angle_error(b.heading_rad, d.heading_rad), kHalfHeading);
    EXPECT_EQ(d.mode, b.mode);
    EXPECT_LE(std::fabs(b.stride_s - d.stride_s), kHalfMilli);
    EXPECT_EQ(d.count, b.count);
    for (int i = 0; i < b.count; ++i) {
      EXPECT_LE(std::fabs(b.points[static_cast<std::size_t>(i)].x_m - d.points[static_cast<std::size_t>(i)].x_m),
                kHalfMilli);
      EXPECT_LE(std::fabs(b.points[static_cast<std::size_t>(i)].y_m - d.points[static_cast<std::size_t>(i)].y_m),
                kHalfMilli);
    }
    EXPECT_EQ(encode(d), p);
  }
}

TEST(LinkDatagram, ControlPeriodStridesDecodeToTheNearestDouble) {
  for (double stride : {0.01, 0.05, 0.1, 0.2, 0.5, 1.0}) {
    StateBeacon b = sample_beacon(2);
    b.stride_s = stride;
    const Bytes p = encode(b);
    StateBeacon d;
    ASSERT_EQ(decode_payload(p.data(), p.size(), d), DecodeStatus::kOk);
    EXPECT_EQ(d.stride_s, stride) << stride;
  }
}

TEST(LinkDatagram, HeadingsAreWrappedIntoOneTurn) {
  StateBeacon b = sample_beacon(0);
  StateBeacon d;
  b.heading_rad = -0.1;
  Bytes p = encode(b);
  ASSERT_EQ(decode_payload(p.data(), p.size(), d), DecodeStatus::kOk);
  EXPECT_NEAR(d.heading_rad, kTwoPi - 0.1, kHalfHeading);
  b.heading_rad = 7.0;
  p = encode(b);
  ASSERT_EQ(decode_payload(p.data(), p.size(), d), DecodeStatus::kOk);
  EXPECT_NEAR(d.heading_rad, 7.0 - kTwoPi, kHalfHeading);
  b.heading_rad = kTwoPi - 1e-6;  // rounds to 2 pi: sent as 0
  p = encode(b);
  ASSERT_EQ(decode_payload(p.data(), p.size(), d), DecodeStatus::kOk);
  EXPECT_EQ(d.heading_rad, 0.0);
}

TEST(LinkDatagram, EncoderRefusesWhatItCannotRepresentAndWritesNothing) {
  Bytes out(kMaxDatagramBytes, 0xEE);
  std::size_t n = 99;
  const auto refuse = [&](const auto& msg, EncodeStatus expected, std::size_t capacity = kMaxDatagramBytes) {
    EXPECT_EQ(encode_payload(msg, out.data(), capacity, n), expected);
    EXPECT_EQ(n, 99u);
    EXPECT_EQ(out, Bytes(kMaxDatagramBytes, 0xEE));
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  LeaderTrajectory t = sample_trajectory();
  t.points[10].x_m = nan;
  refuse(t, EncodeStatus::kNotFinite);
  t = sample_trajectory();
  t.points[3].heading_rad = inf;
  refuse(t, EncodeStatus::kNotFinite);
  t = sample_trajectory();
  t.time_s = nan;
  refuse(t, EncodeStatus::kNotFinite);
  t = sample_trajectory();
  t.points[0].y_m = 2147483.6485;  // one step beyond the s32 millimetres
  refuse(t, EncodeStatus::kOutOfRange);
  t = sample_trajectory();
  t.points[0].vx_mps = 32.768;
  refuse(t, EncodeStatus::kOutOfRange);
  t = sample_trajectory();
  t.points[0].heading_rate_radps = -6.6;
  refuse(t, EncodeStatus::kOutOfRange);
  t = sample_trajectory();
  t.points[0].ax_mps2 = 1e300;
  refuse(t, EncodeStatus::kOutOfRange);
  t = sample_trajectory();
  t.count = 12;
  refuse(t, EncodeStatus::kOutOfRange);
  t.count = -1;
  refuse(t, EncodeStatus::kOutOfRange);
  t = sample_trajectory();
  t.stride_steps = 0;
  refuse(t, EncodeStatus::kOutOfRange);
  t.stride_steps = 256;
  refuse(t, EncodeStatus::kOutOfRange);
  refuse(sample_trajectory(), EncodeStatus::kBufferTooSmall, trajectory_payload_bytes(11) - 1);

  StateBeacon b = sample_beacon();
  b.stride_s = 0.0004;  // rounds to 0 ms
  refuse(b, EncodeStatus::kOutOfRange);
  b.stride_s = 65.536;
  refuse(b, EncodeStatus::kOutOfRange);
  b = sample_beacon();
  b.mode = static_cast<VesselMode>(3);
  refuse(b, EncodeStatus::kOutOfRange);
  b = sample_beacon();
  b.count = 22;
  refuse(b, EncodeStatus::kOutOfRange);
  b = sample_beacon();
  b.points[20].y_m = -inf;
  refuse(b, EncodeStatus::kNotFinite);
  refuse(sample_beacon(), EncodeStatus::kBufferTooSmall, beacon_payload_bytes(21) - 1);
}

TEST(LinkDatagram, RangeEndsAreRepresentable) {
  LeaderTrajectory t = sample_trajectory(1);
  t.points[0].x_m = 2147483.647;
  t.points[0].y_m = -2147483.648;
  t.points[0].vx_mps = 32.767;
  t.points[0].vy_mps = -32.768;
  t.points[0].heading_rate_radps = 6.5534;
  t.points[0].heading_accel_radps2 = -32.768;
  const Bytes p = encode(t);
  LeaderTrajectory d;
  ASSERT_EQ(decode_payload(p.data(), p.size(), d), DecodeStatus::kOk);
  EXPECT_DOUBLE_EQ(d.points[0].x_m, 2147483.647);
  EXPECT_DOUBLE_EQ(d.points[0].y_m, -2147483.648);
  EXPECT_DOUBLE_EQ(d.points[0].vy_mps, -32.768);
  EXPECT_DOUBLE_EQ(d.points[0].heading_rate_radps, 6.5534);
}

// A signed-looking datagram whose bytes the test edits before parsing.
Bytes datagram_of(const LeaderTrajectory& t) {
  FleetKey key(test_key_bytes());
  return build(key, 0, 1, kNowNs, t);
}

TEST(LinkDatagram, ParseHeaderNamesEveryFormatFault) {
  const Bytes good = datagram_of(sample_trajectory());
  DatagramHeader h;
  ASSERT_EQ(parse_header(good.data(), good.size(), h), DecodeStatus::kOk);
  EXPECT_EQ(h.type, MessageType::kLeaderTrajectory);
  EXPECT_EQ(h.fleet_id, 7);
  EXPECT_EQ(h.sender_id, 0);
  EXPECT_EQ(h.sequence, 1u);
  EXPECT_EQ(h.send_time_ns, kNowNs);
  EXPECT_EQ(h.payload_bytes, 252);

  const auto status_of = [](const Bytes& b) {
    DatagramHeader sentinel;
    sentinel.sequence = 424242;
    const DecodeStatus s = parse_header(b.data(), b.size(), sentinel);
    if (s != DecodeStatus::kOk) {
      EXPECT_EQ(sentinel.sequence, 424242u) << "out written on a failure";
    }
    return s;
  };
  EXPECT_EQ(parse_header(nullptr, 100, h), DecodeStatus::kShort);
  EXPECT_EQ(status_of(Bytes(good.begin(), good.begin() + 41)), DecodeStatus::kShort);
  Bytes b = good;
  b[0] = 0x56;
  EXPECT_EQ(status_of(b), DecodeStatus::kBadMagic);
  b = good;
  b[1] = 0;
  EXPECT_EQ(status_of(b), DecodeStatus::kBadMagic);
  b = good;
  b[2] = 2;
  EXPECT_EQ(status_of(b), DecodeStatus::kBadVersion);
  b = good;
  b[3] = 0;
  EXPECT_EQ(status_of(b), DecodeStatus::kBadType);
  b[3] = 3;
  EXPECT_EQ(status_of(b), DecodeStatus::kBadType);
  b = good;
  b[7] = 1;
  EXPECT_EQ(status_of(b), DecodeStatus::kBadField);
  b = good;
  b[24] = static_cast<std::uint8_t>(b[24] + 1);  // payload length no longer the datagram's
  EXPECT_EQ(status_of(b), DecodeStatus::kBadLength);
  b = good;
  b.push_back(0);  // one byte more than header + payload + tag
  EXPECT_EQ(status_of(b), DecodeStatus::kBadLength);
  b = good;
  b[kHeaderBytes + 9] = 12;  // count over 11
  EXPECT_EQ(status_of(b), DecodeStatus::kBadField);
  b[kHeaderBytes + 9] = 10;  // count 10 in a payload of 11 points
  EXPECT_EQ(status_of(b), DecodeStatus::kBadLength);
  Bytes big(kMaxDatagramBytes + 1, 0);
  big[0] = kMagic0;
  big[1] = kMagic1;
  big[2] = kVersion;
  EXPECT_EQ(status_of(big), DecodeStatus::kBadLength);

  // A beacon's count is at payload byte 15.
  FleetKey key(test_key_bytes());
  b = build(key, 2, 1, kNowNs, sample_beacon());
  ASSERT_EQ(status_of(b), DecodeStatus::kOk);
  b[kHeaderBytes + 15] = 22;
  EXPECT_EQ(status_of(b), DecodeStatus::kBadField);
  // A payload shorter than its fixed part.
  b = build(key, 2, 1, kNowNs, sample_beacon(0));
  b[3] = static_cast<std::uint8_t>(MessageType::kLeaderTrajectory);  // 18 bytes: enough for a trajectory's 10,
  b[kHeaderBytes + 9] = 0;                                            // whose count 0 needs exactly 10
  EXPECT_EQ(status_of(b), DecodeStatus::kBadLength);
  b = build(key, 0, 1, kNowNs, sample_trajectory(0));
  b[3] = static_cast<std::uint8_t>(MessageType::kStateBeacon);  // 10 bytes: fewer than a beacon's 18
  EXPECT_EQ(status_of(b), DecodeStatus::kShort);
}

TEST(LinkDatagram, DecodePayloadRefusesValuesOutsideTheirDomain) {
  const Bytes good_t = encode(sample_trajectory());
  LeaderTrajectory t;
  t.time_s = -77.0;
  Bytes p = good_t;
  p[kTrajectoryMaxPoints * 22 - 22 + 10 + 16] = 0x70;  // last point's heading raw 62832 = 0xF570
  p[kTrajectoryMaxPoints * 22 - 22 + 10 + 17] = 0xF5;
  EXPECT_EQ(decode_payload(p.data(), p.size(), t), DecodeStatus::kBadField);
  p = good_t;
  p[8] = 0;  // stride 0
  EXPECT_EQ(decode_payload(p.data(), p.size(), t), DecodeStatus::kBadField);
  p = good_t;
  for (int i = 0; i < 6; ++i) p[static_cast<std::size_t>(i)] = 0;  // time_s = +infinity, 0x7FF0000000000000
  p[6] = 0xF0;
  p[7] = 0x7F;
  EXPECT_EQ(decode_payload(p.data(), p.size(), t), DecodeStatus::kBadField);
  EXPECT_EQ(decode_payload(good_t.data(), good_t.size() - 1, t), DecodeStatus::kBadLength);
  EXPECT_EQ(decode_payload(good_t.data(), 9, t), DecodeStatus::kShort);
  EXPECT_EQ(t.time_s, -77.0) << "out written on a failure";

  const Bytes good_b = encode(sample_beacon());
  StateBeacon b;
  b.x_m = -77.0;
  p = good_b;
  p[14] = 3;  // mode
  EXPECT_EQ(decode_payload(p.data(), p.size(), b), DecodeStatus::kBadField);
  p = good_b;
  p[16] = 0;  // stride 0 ms
  p[17] = 0;
  EXPECT_EQ(decode_payload(p.data(), p.size(), b), DecodeStatus::kBadField);
  p = good_b;
  p[12] = 0xFF;  // heading raw 65535
  p[13] = 0xFF;
  EXPECT_EQ(decode_payload(p.data(), p.size(), b), DecodeStatus::kBadField);
  EXPECT_EQ(decode_payload(nullptr, 0, b), DecodeStatus::kShort);
  EXPECT_EQ(b.x_m, -77.0) << "out written on a failure";
}

TEST(LinkDatagram, StatusNamesAreDistinct) {
  EXPECT_STREQ(to_string(DecodeStatus::kBadMagic), "bad_magic");
  EXPECT_STREQ(to_string(EncodeStatus::kSequenceExhausted), "sequence_exhausted");
  EXPECT_STREQ(to_string(static_cast<DecodeStatus>(99)), "unknown");
}

}  // namespace codec_tests
}  // namespace usv::link::test
