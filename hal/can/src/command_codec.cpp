// Command PGNs: our force command (proprietary single), 127245 Rudder, 128006 Thruster Control.
#include "can/codec.hpp"
#include "can/pgn.hpp"
#include "field_io.hpp"

namespace usv::can {
namespace {

using detail::FieldSpec;
// Force command after the 2-byte header: seq 6 bits, tau_u u14 5 mN, tau_p / tau_r s14 2 mN m.
constexpr FieldSpec kTauU{0.005, 14, false};
constexpr FieldSpec kTauMoment{0.002, 14, true};
constexpr FieldSpec kAngleS16{1e-4, 16, true};
constexpr FieldSpec kSpeedPercent{1.0, 8, false, 0.0, 100.0};
constexpr FieldSpec kTimeoutS{kThrusterTimeoutResolutionS, 8, false};  // 5 ms per bit, raw 0..252
constexpr FieldSpec kAzimuthU16{1e-4, 16, false};
constexpr std::uint8_t kRetractRaw = 2;  // THRUSTER_RETRACT_CONTROL: 0 off, 1 extend, 2 retract

}  // namespace

CodecStatus encode(const ForceCommand& msg, const Identifier& id, hal::CanFrame& out) {
  detail::SingleFrame f;
  detail::put_proprietary_header(f.data.data());
  detail::FieldWriter w(f.data.data());
  w.put_raw(16, 6, msg.sequence % 64u);  // wraps by design: a rolling counter
  w.put(22, kTauU, msg.tau_u_n);
  w.put(36, kTauMoment, msg.tau_p_nm);
  w.put(50, kTauMoment, msg.tau_r_nm);
  return detail::finish_single(w, f, id, kPgnForceCommand, out);
}

CodecStatus decode(const std::uint8_t* payload, std::size_t length, ForceCommand& out) {
  if (const auto s = detail::check_proprietary(payload, length, 8); s != CodecStatus::kOk) return s;
  out.sequence = static_cast<std::uint8_t>(detail::get_bits(payload, 16, 6));
  out.tau_u_n = detail::get_field(payload, 22, kTauU);
  out.tau_p_nm = detail::get_field(payload, 36, kTauMoment);
  out.tau_r_nm = detail::get_field(payload, 50, kTauMoment);
  return CodecStatus::kOk;
}

CodecStatus encode(const RudderOrder& msg, const Identifier& id, hal::CanFrame& out) {
  detail::SingleFrame f;
  detail::FieldWriter w(f.data.data());
  w.put_raw(0, 8, msg.instance);
  w.put_checked(8, 3, msg.direction_order);  // bits 3-7 of byte 1 stay reserved (1)
  w.put(16, kAngleS16, msg.angle_order_rad);
  w.put(32, kAngleS16, msg.position_rad);
  return detail::finish_single(w, f, id, kPgnRudder, out);
}

CodecStatus decode(const std::uint8_t* payload, std::size_t length, RudderOrder& out) {
  if (const auto s = detail::check_length(payload, length, 6); s != CodecStatus::kOk) return s;
  out.instance = payload[0];
  out.direction_order = static_cast<std::uint8_t>(payload[1] & 0x07u);
  out.angle_order_rad = detail::get_field(payload, 16, kAngleS16);
  out.position_rad = detail::get_field(payload, 32, kAngleS16);
  return CodecStatus::kOk;
}

CodecStatus encode(const ThrusterControl& msg, const Identifier& id, hal::CanFrame& out) {
  detail::SingleFrame f;
  detail::FieldWriter w(f.data.data());
  w.put_raw(0, 8, msg.sid);
  w.put_raw(8, 8, msg.identifier);
  w.put_checked(16, 4, msg.direction);
  w.put_raw(20, 2, msg.power_enable ? 1u : 0u);
  w.put_raw(22, 2, msg.retract ? kRetractRaw : 0u);
  w.put(24, kSpeedPercent, msg.speed_percent);
  w.put_raw(32, 8, msg.events);
  w.put(40, kTimeoutS, msg.command_timeout_s);
  w.put(48, kAzimuthU16, msg.azimuth_rad);
  return detail::finish_single(w, f, id, kPgnThrusterControl, out);
}

CodecStatus decode(const std::uint8_t* payload, std::size_t length, ThrusterControl& out) {
  if (const auto s = detail::check_length(payload, length, 8); s != CodecStatus::kOk) return s;
  out.sid = payload[0];
  out.identifier = payload[1];
  out.direction = static_cast<std::uint8_t>(payload[2] & 0x0Fu);
  out.power_enable = ((payload[2] >> 4) & 0x3u) == 1u;
  out.retract = ((payload[2] >> 6) & 0x3u) == kRetractRaw;
  out.speed_percent = detail::get_field(payload, 24, kSpeedPercent);
  out.events = payload[4];
  out.command_timeout_s = detail::get_field(payload, 40, kTimeoutS);
  out.azimuth_rad = detail::get_field(payload, 48, kAzimuthU16);
  return CodecStatus::kOk;
}

}  // namespace usv::can
