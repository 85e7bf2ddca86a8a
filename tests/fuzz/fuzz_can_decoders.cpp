// Fuzz target: every message decoder of hal/can/include/can/codec.hpp.
//
// Input: [selector][dlc][bytes...]. selector % 10 picks the message. A single-frame message gets
// a payload of exactly (dlc & 0x0F) bytes (0..15: short, right and over-long DLCs), taken from the
// input and padded with 0xFF; a fast-packet message (130578, 0x1FF10) gets all remaining bytes.
// The payload lives in a heap block of exactly that length, so ASan sees any read past it.
//
// What the codec promises and is checked here (docs/can.md, codec.hpp):
//  - `out` is written only on kOk (a sentinel message must survive every failure);
//  - on kOk every present field is finite and within the usable raw range of its field
//    ([min, max - 3] times the resolution; the three top raw values decode to nullopt), the
//    bit fields within their widths, FailsafeReason < 11, trajectory count <= 11 and the
//    payload length equal to the count's length;
//  - re-encoding a decoded message gives kOk and decodes to the same message, except where
//    the documented encoder rules say otherwise: a latitude / longitude / speed_percent outside
//    its physical domain is kOutOfRange, a trajectory point beyond the 32-bit position range
//    is kOutOfRange, and headings >= 2 pi come back wrapped into [0, 2 pi).
// Not asserted (not promised by the decoder): that latitude, longitude or speed_percent lie in
// their physical domain; the firmware checks decoded sensor values itself (docs/firmware.md).
#include <cmath>
#include <cstring>
#include <memory>
#include <numbers>
#include <optional>

#include "can/codec.hpp"
#include "can/pgn.hpp"
#include "fuzz_support.hpp"

namespace {

using namespace usv::can;
using usv::fuzz::ByteReader;

// Usable range of a field: raw in [min_raw, max_raw - 3] times the resolution, computed the way
// the decoder computes a value (double(raw) * resolution), so the ends compare exactly.
struct Range {
  double lo, hi;
};
Range signed_range(unsigned bits, double res) {
  const auto half = std::int64_t{1} << (bits - 1);
  return {static_cast<double>(-half) * res, static_cast<double>(half - 1 - 3) * res};
}
Range unsigned_range(unsigned bits, double res) {
  return {0.0, static_cast<double>((std::int64_t{1} << bits) - 1 - 3) * res};
}

const Range kLatLon = signed_range(32, 1e-7);
const Range kAngle = signed_range(16, 1e-4);
const Range kRate = signed_range(32, 3.125e-8);
const Range kSpeed = signed_range(16, 1e-3);
const Range kTauU = unsigned_range(14, 0.005);
const Range kTauMoment = signed_range(14, 0.002);
const Range kPercent = unsigned_range(8, 1.0);
const Range kTimeout = unsigned_range(8, 0.005);  // 128006: 5 ms per bit, 0 .. 1.26 s
const Range kAzimuth = unsigned_range(16, 1e-4);
const Range kStepTime = unsigned_range(16, 1e-5);
const Range kAbsPosition = signed_range(32, 1e-3);
const Range kVelocity = signed_range(16, 1e-3);
const Range kAccel = signed_range(16, 1e-4);
const Range kHeading = unsigned_range(16, 1e-4);
// Point i >= 1: point 0 (s32) plus a s16 offset in [-32768, 32764] raw.
const Range kRelPosition = {static_cast<double>(-(std::int64_t{1} << 31) - 32768) * 1e-3,
                            static_cast<double>((std::int64_t{1} << 31) - 4 + 32764) * 1e-3};

void in_range(double v, Range r, const char* what) {
  FUZZ_CHECK(std::isfinite(v), what);
  FUZZ_CHECK(v >= r.lo && v <= r.hi, what);
}
void in_range(const std::optional<double>& v, Range r, const char* what) {
  if (v) in_range(*v, r, what);
}

// Bitwise equality of optional values (a sentinel NaN compares equal to itself).
bool same(const std::optional<double>& a, const std::optional<double>& b) {
  if (a.has_value() != b.has_value()) return false;
  return !a || std::memcmp(&*a, &*b, sizeof(double)) == 0;
}
bool same(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

bool same(const PositionRapid& a, const PositionRapid& b) {
  return same(a.latitude_deg, b.latitude_deg) && same(a.longitude_deg, b.longitude_deg);
}
bool same(const Attitude& a, const Attitude& b) {
  return a.sid == b.sid && same(a.yaw_rad, b.yaw_rad) && same(a.pitch_rad, b.pitch_rad) && same(a.roll_rad, b.roll_rad);
}
bool same(const RateOfTurn& a, const RateOfTurn& b) { return a.sid == b.sid && same(a.rate_radps, b.rate_radps); }
bool same(const SpeedComponents& a, const SpeedComponents& b) {
  return same(a.water_longitudinal_mps, b.water_longitudinal_mps) && same(a.water_transverse_mps, b.water_transverse_mps) &&
         same(a.ground_longitudinal_mps, b.ground_longitudinal_mps) &&
         same(a.ground_transverse_mps, b.ground_transverse_mps) && same(a.stern_water_mps, b.stern_water_mps) &&
         same(a.stern_ground_mps, b.stern_ground_mps);
}
bool same(const RollRate& a, const RollRate& b) { return a.sid == b.sid && same(a.roll_rate_radps, b.roll_rate_radps); }
bool same(const ForceCommand& a, const ForceCommand& b) {
  return a.sequence == b.sequence && same(a.tau_u_n, b.tau_u_n) && same(a.tau_p_nm, b.tau_p_nm) &&
         same(a.tau_r_nm, b.tau_r_nm);
}
bool same(const RudderOrder& a, const RudderOrder& b) {
  return a.instance == b.instance && a.direction_order == b.direction_order &&
         same(a.angle_order_rad, b.angle_order_rad) && same(a.position_rad, b.position_rad);
}
bool same(const ThrusterControl& a, const ThrusterControl& b) {
  return a.sid == b.sid && a.identifier == b.identifier && a.direction == b.direction &&
         a.power_enable == b.power_enable && a.retract == b.retract && same(a.speed_percent, b.speed_percent) &&
         a.events == b.events && same(a.command_timeout_s, b.command_timeout_s) && same(a.azimuth_rad, b.azimuth_rad);
}
bool same(const ControllerStatus& a, const ControllerStatus& b) {
  return a.mode == b.mode && a.reason == b.reason && a.solver_status == b.solver_status &&
         a.solver_iterations == b.solver_iterations && a.fallback == b.fallback && same(a.step_time_s, b.step_time_s) &&
         a.overrun_count == b.overrun_count;
}
bool same(const TrajectoryPoint& a, const TrajectoryPoint& b) {
  return same(a.x_m, b.x_m) && same(a.y_m, b.y_m) && same(a.vx_mps, b.vx_mps) && same(a.vy_mps, b.vy_mps) &&
         same(a.ax_mps2, b.ax_mps2) && same(a.ay_mps2, b.ay_mps2) && same(a.heading_rad, b.heading_rad) &&
         same(a.heading_rate_radps, b.heading_rate_radps) && same(a.heading_accel_radps2, b.heading_accel_radps2);
}
bool same(const LeaderTrajectory& a, const LeaderTrajectory& b) {
  if (a.time_ms != b.time_ms || a.stride_steps != b.stride_steps || a.flags != b.flags || a.count != b.count) {
    return false;
  }
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    if (!same(a.points[i], b.points[i])) return false;
  }
  return true;
}

// A message no decoder can produce (NaN payloads, odd enums): survives every failed decode.
constexpr double kSentinel = -1234.5;
std::optional<double> sentinel_value() { return __builtin_nan("0x5e5e"); }
void fill_sentinel(PositionRapid& m) { m.latitude_deg = m.longitude_deg = sentinel_value(); }
void fill_sentinel(Attitude& m) {
  m.sid = 0x5E;
  m.yaw_rad = m.pitch_rad = m.roll_rad = sentinel_value();
}
void fill_sentinel(RateOfTurn& m) {
  m.sid = 0x5E;
  m.rate_radps = sentinel_value();
}
void fill_sentinel(SpeedComponents& m) {
  m.water_longitudinal_mps = m.water_transverse_mps = m.ground_longitudinal_mps = m.ground_transverse_mps =
      m.stern_water_mps = m.stern_ground_mps = sentinel_value();
}
void fill_sentinel(RollRate& m) {
  m.sid = 0x5E;
  m.roll_rate_radps = sentinel_value();
}
void fill_sentinel(ForceCommand& m) {
  m.sequence = 200;
  m.tau_u_n = m.tau_p_nm = m.tau_r_nm = sentinel_value();
}
void fill_sentinel(RudderOrder& m) {
  m.instance = 0x5E;
  m.direction_order = 200;
  m.angle_order_rad = m.position_rad = sentinel_value();
}
void fill_sentinel(ThrusterControl& m) {
  m.sid = 0x5E;
  m.identifier = 0x5E;
  m.direction = 200;
  m.power_enable = true;
  m.retract = true;
  m.events = 0x5E;
  m.speed_percent = m.command_timeout_s = m.azimuth_rad = sentinel_value();
}
void fill_sentinel(ControllerStatus& m) {
  m.mode = static_cast<ControllerMode>(200);
  m.reason = static_cast<FailsafeReason>(200);
  m.solver_status = 0x5E;
  m.solver_iterations = 0x5E;
  m.fallback = true;
  m.step_time_s = sentinel_value();
  m.overrun_count = 60000;
}
void fill_sentinel(LeaderTrajectory& m) {
  m.time_ms = 0x5E5E5E5E;
  m.stride_steps = 0x5E;
  m.flags = 0x5E;
  m.count = 200;
  for (TrajectoryPoint& p : m.points) {
    p.x_m = p.y_m = p.vx_mps = p.vy_mps = p.ax_mps2 = p.ay_mps2 = kSentinel;
    p.heading_rad = p.heading_rate_radps = p.heading_accel_radps2 = kSentinel;
  }
}

// Field ranges of a decoded message.
void check_fields(const PositionRapid& m) {
  in_range(m.latitude_deg, kLatLon, "129025 latitude");
  in_range(m.longitude_deg, kLatLon, "129025 longitude");
}
void check_fields(const Attitude& m) {
  in_range(m.yaw_rad, kAngle, "127257 yaw");
  in_range(m.pitch_rad, kAngle, "127257 pitch");
  in_range(m.roll_rad, kAngle, "127257 roll");
}
void check_fields(const RateOfTurn& m) { in_range(m.rate_radps, kRate, "127251 rate"); }
void check_fields(const SpeedComponents& m) {
  for (const auto* v : {&m.water_longitudinal_mps, &m.water_transverse_mps, &m.ground_longitudinal_mps,
                        &m.ground_transverse_mps, &m.stern_water_mps, &m.stern_ground_mps}) {
    in_range(*v, kSpeed, "130578 speed");
  }
}
void check_fields(const RollRate& m) { in_range(m.roll_rate_radps, kRate, "roll rate"); }
void check_fields(const ForceCommand& m) {
  FUZZ_CHECK(m.sequence < 64, "force command sequence is 6 bits");
  in_range(m.tau_u_n, kTauU, "force command tau_u");
  in_range(m.tau_p_nm, kTauMoment, "force command tau_p");
  in_range(m.tau_r_nm, kTauMoment, "force command tau_r");
}
void check_fields(const RudderOrder& m) {
  FUZZ_CHECK(m.direction_order <= 7, "127245 direction order is 3 bits");
  in_range(m.angle_order_rad, kAngle, "127245 angle order");
  in_range(m.position_rad, kAngle, "127245 position");
}
void check_fields(const ThrusterControl& m) {
  FUZZ_CHECK(m.direction <= 15, "128006 direction is 4 bits");
  in_range(m.speed_percent, kPercent, "128006 speed");
  in_range(m.command_timeout_s, kTimeout, "128006 timeout");
  in_range(m.azimuth_rad, kAzimuth, "128006 azimuth");
}
void check_fields(const ControllerStatus& m) {
  FUZZ_CHECK(static_cast<unsigned>(m.mode) <= 3, "status mode is 2 bits");
  FUZZ_CHECK(static_cast<unsigned>(m.reason) < kFailsafeReasonCount, "status reason < 11");
  FUZZ_CHECK(m.overrun_count <= 255, "status overrun count is 8 bits");
  in_range(m.step_time_s, kStepTime, "status step time");
}
void check_fields(const LeaderTrajectory& m) {
  FUZZ_CHECK(m.count <= kTrajectoryMaxPoints, "trajectory count <= 11");
  for (int i = 0; i < m.count; ++i) {
    const TrajectoryPoint& p = m.points[static_cast<std::size_t>(i)];
    in_range(p.x_m, i == 0 ? kAbsPosition : kRelPosition, "trajectory x");
    in_range(p.y_m, i == 0 ? kAbsPosition : kRelPosition, "trajectory y");
    in_range(p.vx_mps, kVelocity, "trajectory vx");
    in_range(p.vy_mps, kVelocity, "trajectory vy");
    in_range(p.ax_mps2, kAccel, "trajectory ax");
    in_range(p.ay_mps2, kAccel, "trajectory ay");
    in_range(p.heading_rad, kHeading, "trajectory heading");
    in_range(p.heading_rate_radps, kAngle, "trajectory heading rate");
    in_range(p.heading_accel_radps2, kAngle, "trajectory heading acceleration");
  }
}

// Re-encoding: kOk unless a documented encoder rule refuses the decoded value.
bool encodable(const PositionRapid& m) {
  return (!m.latitude_deg || std::fabs(*m.latitude_deg) <= 90.0) &&
         (!m.longitude_deg || std::fabs(*m.longitude_deg) <= 180.0);
}
bool encodable(const ThrusterControl& m) { return !m.speed_percent || *m.speed_percent <= 100.0; }
template <typename Msg>
bool encodable(const Msg&) {
  return true;
}
bool encodable(const LeaderTrajectory& m) {
  for (int i = 0; i < m.count; ++i) {
    const TrajectoryPoint& p = m.points[static_cast<std::size_t>(i)];
    if (p.x_m < kAbsPosition.lo || p.x_m > kAbsPosition.hi || p.y_m < kAbsPosition.lo || p.y_m > kAbsPosition.hi) {
      return false;
    }
  }
  return true;
}

// Single-frame messages go through a frame, fast-packet ones through the payload encoder.
template <typename Msg>
CodecStatus reencode(const Msg& m, std::uint8_t* out, std::size_t& length) {
  usv::hal::CanFrame frame;
  const CodecStatus s = encode(m, Identifier{}, frame);
  if (s == CodecStatus::kOk) {
    FUZZ_CHECK(frame.length == 8, "single frames are sent with 8 bytes");
    std::memcpy(out, frame.data.data(), 8);
    length = 8;
  }
  return s;
}
CodecStatus reencode(const SpeedComponents& m, std::uint8_t* out, std::size_t& length) {
  return encode_payload(m, out, length);
}
CodecStatus reencode(const LeaderTrajectory& m, std::uint8_t* out, std::size_t& length) {
  return encode_payload(m, out, length);
}

// The decoded message again after encode + decode; headings >= 2 pi come back wrapped.
template <typename Msg>
void check_same_after_round_trip(const Msg& a, const Msg& b) {
  FUZZ_CHECK(same(a, b), "round trip changed the message");
}
void check_same_after_round_trip(const LeaderTrajectory& a, const LeaderTrajectory& b) {
  LeaderTrajectory wrapped = a;
  for (int i = 0; i < a.count; ++i) {
    const double h = a.points[static_cast<std::size_t>(i)].heading_rad;
    const double h2 = b.points[static_cast<std::size_t>(i)].heading_rad;
    if (h >= 2.0 * std::numbers::pi) {
      FUZZ_CHECK(std::fabs(h2 - (h - 2.0 * std::numbers::pi)) <= 1e-4, "trajectory heading wraps into [0, 2 pi)");
      wrapped.points[static_cast<std::size_t>(i)].heading_rad = h2;
    }
  }
  FUZZ_CHECK(same(wrapped, b), "trajectory round trip");
}

// Framing promised on kOk: the proprietary header, the trajectory's exact payload length.
template <typename Msg>
void check_framing(const Msg&, const std::uint8_t*, std::size_t) {}
void check_header(const std::uint8_t* payload, std::size_t length) {
  FUZZ_CHECK(length >= 2 && payload[0] == 0xFC && payload[1] == 0x9F, "proprietary header FC 9F");
}
void check_framing(const RollRate&, const std::uint8_t* p, std::size_t n) { check_header(p, n); }
void check_framing(const ForceCommand&, const std::uint8_t* p, std::size_t n) { check_header(p, n); }
void check_framing(const ControllerStatus&, const std::uint8_t* p, std::size_t n) { check_header(p, n); }
void check_framing(const LeaderTrajectory& m, const std::uint8_t* p, std::size_t n) {
  check_header(p, n);
  FUZZ_CHECK(n == trajectory_payload_bytes(m.count), "trajectory payload length matches its count");
}

template <typename Msg>
void run(const std::uint8_t* payload, std::size_t length) {
  Msg out;
  fill_sentinel(out);
  const Msg before = out;
  const CodecStatus s = decode(payload, length, out);
  if (s != CodecStatus::kOk) {
    FUZZ_CHECK(s == CodecStatus::kBadLength || s == CodecStatus::kBadHeader || s == CodecStatus::kOutOfRange,
               "decode failure status");
    FUZZ_CHECK(same(out, before), "out written although the decode failed");
    return;
  }
  check_fields(out);
  check_framing(out, payload, length);

  std::uint8_t buf[kFastPacketMaxBytes];
  std::size_t len = 0;
  const CodecStatus e = reencode(out, buf, len);
  if (!encodable(out)) {
    FUZZ_CHECK(e == CodecStatus::kOutOfRange, "value outside the physical domain must not encode");
    return;
  }
  FUZZ_CHECK(e == CodecStatus::kOk, "a decoded message must encode again");
  Msg again;
  FUZZ_CHECK(decode(buf, len, again) == CodecStatus::kOk, "re-encoded message must decode");
  check_same_after_round_trip(out, again);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  const unsigned selector = in.byte() % 10u;
  const std::uint8_t dlc = in.byte();
  const bool fast = selector == 3 || selector == 9;
  const std::size_t length = fast ? in.remaining() : (dlc & 0x0Fu);
  // Exactly `length` bytes on the heap (at least one allocated so the pointer is never null).
  std::unique_ptr<std::uint8_t[]> payload(new std::uint8_t[length == 0 ? 1 : length]);
  std::size_t got = 0;
  const std::uint8_t* bytes = in.take(length, got);
  std::memset(payload.get(), 0xFF, length == 0 ? 1 : length);
  if (got > 0) std::memcpy(payload.get(), bytes, got);
  const std::uint8_t* p = payload.get();
  switch (selector) {
    case 0: run<PositionRapid>(p, length); break;
    case 1: run<Attitude>(p, length); break;
    case 2: run<RateOfTurn>(p, length); break;
    case 3: run<SpeedComponents>(p, length); break;
    case 4: run<RollRate>(p, length); break;
    case 5: run<ForceCommand>(p, length); break;
    case 6: run<RudderOrder>(p, length); break;
    case 7: run<ThrusterControl>(p, length); break;
    case 8: run<ControllerStatus>(p, length); break;
    default: run<LeaderTrajectory>(p, length); break;
  }
  return 0;
}
