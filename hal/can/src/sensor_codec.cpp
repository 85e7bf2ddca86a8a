// Sensor PGNs: 129025, 127257, 127251, 130578 (standard) and our roll rate (proprietary single).
#include <array>
#include <cstring>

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

}  // namespace usv::can
