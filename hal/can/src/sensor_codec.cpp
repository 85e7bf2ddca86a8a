// Sensor PGNs: 129025, 127257, 127251, 130578, 127250, 129026, 128259 (standard) and our roll
// rate (proprietary single). The layouts of 127250, 129026 and 128259 are canboat's.
#include <array>
#include <cmath>
#include <cstring>
#include <numbers>

#include "can/codec.hpp"
#include "can/pgn.hpp"
#include "field_io.hpp"

namespace usv::can {
namespace {

using detail::FieldSpec;
constexpr FieldSpec kLatitude{1e-7, 32, true, -90.0, 90.0};
constexpr FieldSpec kLongitude{1e-7, 32, true, -180.0, 180.0};
constexpr FieldSpec kAngleS16{1e-4, 16, true};
constexpr FieldSpec kRateS32{3.125e-8, 32, true};
constexpr FieldSpec kSpeedS16{1e-3, 16, true};
constexpr std::size_t kSpeedComponentsBytes = 12;
// canboat's domains: deviation and variation +-3.1415926 rad (usable raw +-31415), speeds 0..655.32 m/s.
constexpr FieldSpec kDeviationS16{1e-4, 16, true, -3.1415926, 3.1415926};
constexpr FieldSpec kSpeedU16{0.01, 16, false, 0.0, 655.32};
// Heading and course: [0, 2 pi] checked by direction_to_raw, which rounds; the decoder reads any
// usable raw value as it is.
constexpr FieldSpec kDirectionU16{1e-4, 16, false};
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr std::int64_t kFullTurnRaw = 62832;  // round(2 pi / 1e-4)
constexpr std::uint64_t kSpeedDirectionNotAvailable = 0xF;

// A direction within half a step of 2 pi would be raw 62832 (6.2832 rad), beyond canboat's RangeMax
// 6.2831852: it is the same direction as 0 and is sent as 0 (wrapped, not clamped).
CodecStatus direction_to_raw(double rad, std::int64_t& raw) {
  if (!std::isfinite(rad)) return CodecStatus::kNotFinite;
  if (rad < 0.0 || rad > kTwoPi) return CodecStatus::kOutOfRange;
  raw = std::llround(rad / kDirectionU16.resolution);
  if (raw >= kFullTurnRaw) raw = 0;
  return CodecStatus::kOk;
}

void put_direction(detail::FieldWriter& w, std::size_t bit_pos, std::optional<double> rad) {
  std::int64_t raw = detail::na_raw(kDirectionU16);
  if (rad) w.fail(direction_to_raw(*rad, raw));
  w.put_raw(bit_pos, 16, static_cast<std::uint64_t>(raw));
}

}  // namespace

CodecStatus encode(const PositionRapid& msg, const Identifier& id, hal::CanFrame& out) {
  detail::SingleFrame f;
  detail::FieldWriter w(f.data.data());
  w.put(0, kLatitude, msg.latitude_deg);
  w.put(32, kLongitude, msg.longitude_deg);
  return detail::finish_single(w, f, id, kPgnPositionRapid, out);
}

CodecStatus decode(const std::uint8_t* payload, std::size_t length, PositionRapid& out) {
  if (const auto s = detail::check_length(payload, length, 8); s != CodecStatus::kOk) return s;
  out.latitude_deg = detail::get_field(payload, 0, kLatitude);
  out.longitude_deg = detail::get_field(payload, 32, kLongitude);
  return CodecStatus::kOk;
}

CodecStatus encode(const Attitude& msg, const Identifier& id, hal::CanFrame& out) {
  detail::SingleFrame f;
  detail::FieldWriter w(f.data.data());
  w.put_raw(0, 8, msg.sid);
  w.put(8, kAngleS16, msg.yaw_rad);
  w.put(24, kAngleS16, msg.pitch_rad);
  w.put(40, kAngleS16, msg.roll_rad);
  return detail::finish_single(w, f, id, kPgnAttitude, out);
}

CodecStatus decode(const std::uint8_t* payload, std::size_t length, Attitude& out) {
  if (const auto s = detail::check_length(payload, length, 7); s != CodecStatus::kOk) return s;
  out.sid = payload[0];
  out.yaw_rad = detail::get_field(payload, 8, kAngleS16);
  out.pitch_rad = detail::get_field(payload, 24, kAngleS16);
  out.roll_rad = detail::get_field(payload, 40, kAngleS16);
  return CodecStatus::kOk;
}

CodecStatus encode(const RateOfTurn& msg, const Identifier& id, hal::CanFrame& out) {
  detail::SingleFrame f;
  detail::FieldWriter w(f.data.data());
  w.put_raw(0, 8, msg.sid);
  w.put(8, kRateS32, msg.rate_radps);
  return detail::finish_single(w, f, id, kPgnRateOfTurn, out);
}

CodecStatus decode(const std::uint8_t* payload, std::size_t length, RateOfTurn& out) {
  if (const auto s = detail::check_length(payload, length, 5); s != CodecStatus::kOk) return s;
  out.sid = payload[0];
  out.rate_radps = detail::get_field(payload, 8, kRateS32);
  return CodecStatus::kOk;
}

CodecStatus encode(const RollRate& msg, const Identifier& id, hal::CanFrame& out) {
  detail::SingleFrame f;
  detail::put_proprietary_header(f.data.data());
  detail::FieldWriter w(f.data.data());
  w.put_raw(16, 8, msg.sid);
  w.put(24, kRateS32, msg.roll_rate_radps);
  return detail::finish_single(w, f, id, kPgnRollRate, out);
}

CodecStatus decode(const std::uint8_t* payload, std::size_t length, RollRate& out) {
  if (const auto s = detail::check_proprietary(payload, length, 7); s != CodecStatus::kOk) return s;
  out.sid = payload[2];
  out.roll_rate_radps = detail::get_field(payload, 24, kRateS32);
  return CodecStatus::kOk;
}

CodecStatus encode_payload(const SpeedComponents& msg, std::uint8_t* out, std::size_t& length) {
  std::array<std::uint8_t, kSpeedComponentsBytes> data{};
  detail::FieldWriter w(data.data());
  w.put(0, kSpeedS16, msg.water_longitudinal_mps);
  w.put(16, kSpeedS16, msg.water_transverse_mps);
  w.put(32, kSpeedS16, msg.ground_longitudinal_mps);
  w.put(48, kSpeedS16, msg.ground_transverse_mps);
  w.put(64, kSpeedS16, msg.stern_water_mps);
  w.put(80, kSpeedS16, msg.stern_ground_mps);
  if (w.status() != CodecStatus::kOk) return w.status();
  std::memcpy(out, data.data(), kSpeedComponentsBytes);
  length = kSpeedComponentsBytes;
  return CodecStatus::kOk;
}

CodecStatus encode(const SpeedComponents& msg, const Identifier& id, std::uint8_t sequence,
                   FastPacketFrames& out) {
  if (const auto s = detail::check_pgn(id, kPgnSpeedComponents); s != CodecStatus::kOk) return s;
  std::array<std::uint8_t, kSpeedComponentsBytes> data{};
  std::size_t length = 0;
  if (const auto s = encode_payload(msg, data.data(), length); s != CodecStatus::kOk) return s;
  Identifier full = id;
  full.pgn = kPgnSpeedComponents;
  return encode_fast_packet(pack_identifier(full), sequence, data.data(), length, out);
}

CodecStatus decode(const std::uint8_t* payload, std::size_t length, SpeedComponents& out) {
  if (const auto s = detail::check_length(payload, length, kSpeedComponentsBytes); s != CodecStatus::kOk) {
    return s;
  }
  out.water_longitudinal_mps = detail::get_field(payload, 0, kSpeedS16);
  out.water_transverse_mps = detail::get_field(payload, 16, kSpeedS16);
  out.ground_longitudinal_mps = detail::get_field(payload, 32, kSpeedS16);
  out.ground_transverse_mps = detail::get_field(payload, 48, kSpeedS16);
  out.stern_water_mps = detail::get_field(payload, 64, kSpeedS16);
  out.stern_ground_mps = detail::get_field(payload, 80, kSpeedS16);
  return CodecStatus::kOk;
}

// 127250: B0 SID, B1-2 heading, B3-4 deviation, B5-6 variation, B7 bits 0-1 reference, 2-7 reserved.
CodecStatus encode(const VesselHeading& msg, const Identifier& id, hal::CanFrame& out) {
  detail::SingleFrame f;
  detail::FieldWriter w(f.data.data());
  w.put_raw(0, 8, msg.sid);
  put_direction(w, 8, msg.heading_rad);
  w.put(24, kDeviationS16, msg.deviation_rad);
  w.put(40, kDeviationS16, msg.variation_rad);
  w.put_checked(56, 2, msg.reference);
  return detail::finish_single(w, f, id, kPgnVesselHeading, out);
}

CodecStatus decode(const std::uint8_t* payload, std::size_t length, VesselHeading& out) {
  if (const auto s = detail::check_length(payload, length, 8); s != CodecStatus::kOk) return s;
  out.sid = payload[0];
  out.heading_rad = detail::get_field(payload, 8, kDirectionU16);
  out.deviation_rad = detail::get_field(payload, 24, kDeviationS16);
  out.variation_rad = detail::get_field(payload, 40, kDeviationS16);
  out.reference = static_cast<std::uint8_t>(payload[7] & 0x3u);
  return CodecStatus::kOk;
}

// 129026: B0 SID, B1 bits 0-1 COG reference, 2-7 reserved, B2-3 COG, B4-5 SOG, B6-7 reserved.
CodecStatus encode(const CogSogRapid& msg, const Identifier& id, hal::CanFrame& out) {
  detail::SingleFrame f;
  detail::FieldWriter w(f.data.data());
  w.put_raw(0, 8, msg.sid);
  w.put_checked(8, 2, msg.cog_reference);
  put_direction(w, 16, msg.cog_rad);
  w.put(32, kSpeedU16, msg.sog_mps);
  return detail::finish_single(w, f, id, kPgnCogSogRapid, out);
}

CodecStatus decode(const std::uint8_t* payload, std::size_t length, CogSogRapid& out) {
  if (const auto s = detail::check_length(payload, length, 6); s != CodecStatus::kOk) return s;
  out.sid = payload[0];
  out.cog_reference = static_cast<std::uint8_t>(payload[1] & 0x3u);
  out.cog_rad = detail::get_field(payload, 16, kDirectionU16);
  out.sog_mps = detail::get_field(payload, 32, kSpeedU16);
  return CodecStatus::kOk;
}

// 128259: B0 SID, B1-2 water, B3-4 ground, B5 water reference type, B6 bits 0-3 speed direction
// (not available), then 12 reserved bits.
CodecStatus encode(const Speed& msg, const Identifier& id, hal::CanFrame& out) {
  detail::SingleFrame f;
  detail::FieldWriter w(f.data.data());
  w.put_raw(0, 8, msg.sid);
  w.put(8, kSpeedU16, msg.water_mps);
  w.put(24, kSpeedU16, msg.ground_mps);
  w.put_raw(40, 8, msg.water_reference_type);
  w.put_raw(48, 4, kSpeedDirectionNotAvailable);
  return detail::finish_single(w, f, id, kPgnSpeedWater, out);
}

CodecStatus decode(const std::uint8_t* payload, std::size_t length, Speed& out) {
  if (const auto s = detail::check_length(payload, length, 6); s != CodecStatus::kOk) return s;
  out.sid = payload[0];
  out.water_mps = detail::get_field(payload, 8, kSpeedU16);
  out.ground_mps = detail::get_field(payload, 24, kSpeedU16);
  out.water_reference_type = payload[5];
  return CodecStatus::kOk;
}

}  // namespace usv::can
