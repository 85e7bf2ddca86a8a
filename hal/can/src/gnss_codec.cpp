// 129029 GNSS Position Data (canboat's layout), fast-packet. Bits: 0 SID, 8 date u16, 24 time u32
// 1e-4 s, 56 latitude s64 1e-16 deg, 120 longitude s64, 184 altitude s64 1e-6 m, 248 GNSS type u4,
// 252 method u4, 256 integrity u2, 258 reserved 6, 264 SVs u8, 272 HDOP s16 0.01, 288 PDOP s16,
// 304 geoidal separation s32 0.01 m, 336 reference stations u8 (43 bytes); then per station type
// u4, id u12, age of corrections u16 0.01 s.
#include <array>
#include <cstring>

#include "can/codec.hpp"
#include "can/pgn.hpp"
#include "field_io.hpp"

namespace usv::can {
namespace {

using detail::Field64Spec;
using detail::FieldSpec;
constexpr FieldSpec kTimeOfDay{kSystemTimeResolutionS, 32, false, 0.0, kSystemTimeMaxS};
constexpr Field64Spec kLatitude64{1e16, -90.0, 90.0};
constexpr Field64Spec kLongitude64{1e16, -180.0, 180.0};
// canboat's RangeMin / RangeMax; the 2^63 bound of value_to_raw64 comes first.
constexpr Field64Spec kAltitude64{1e6, -9223372036854.78, 9223372036854.78};
// canboat's ranges leave out the most negative raw value of the signed fields.
constexpr FieldSpec kDop{0.01, 16, true, -327.67, 327.64};
constexpr FieldSpec kGeoidalSeparation{0.01, 32, true, -21474836.47, 21474836.44};
constexpr std::uint64_t kNotAvailable16 = 0xFFFF;
constexpr std::uint64_t kNotAvailable8 = 0xFF;

}  // namespace

CodecStatus encode_payload(const GnssPositionData& msg, std::uint8_t* out, std::size_t& length) {
  std::array<std::uint8_t, kGnssPositionFixedBytes> data{};
  data.fill(0xFF);  // the reserved bits are 1
  detail::FieldWriter w(data.data());
  w.put_raw(0, 8, msg.sid);
  if (msg.date_days && *msg.date_days > kSystemTimeMaxDays) w.fail(CodecStatus::kOutOfRange);
  w.put_raw(8, 16, msg.date_days ? *msg.date_days : kNotAvailable16);
  w.put(24, kTimeOfDay, msg.time_s);
  w.put64(56, kLatitude64, msg.latitude_deg);
  w.put64(120, kLongitude64, msg.longitude_deg);
  w.put64(184, kAltitude64, msg.altitude_m);
  w.put_checked(248, 4, msg.gnss_type);
  w.put_checked(252, 4, static_cast<std::uint8_t>(msg.method));
  w.put_checked(256, 2, msg.integrity);
  if (msg.satellites && *msg.satellites > kGnssMaxSatellites) w.fail(CodecStatus::kOutOfRange);
  w.put_raw(264, 8, msg.satellites ? *msg.satellites : kNotAvailable8);
  w.put(272, kDop, msg.hdop);
  w.put(288, kDop, msg.pdop);
  w.put(304, kGeoidalSeparation, msg.geoidal_separation_m);
  w.put_raw(336, 8, 0);  // no reference station follows
  if (w.status() != CodecStatus::kOk) return w.status();
  std::memcpy(out, data.data(), kGnssPositionFixedBytes);
  length = kGnssPositionFixedBytes;
  return CodecStatus::kOk;
}

CodecStatus encode(const GnssPositionData& msg, const Identifier& id, std::uint8_t sequence,
                   FastPacketFrames& out) {
  if (const auto s = detail::check_pgn(id, kPgnGnssPositionData); s != CodecStatus::kOk) return s;
  std::array<std::uint8_t, kGnssPositionFixedBytes> data{};
  std::size_t length = 0;
  if (const auto s = encode_payload(msg, data.data(), length); s != CodecStatus::kOk) return s;
  Identifier full = id;
  full.pgn = kPgnGnssPositionData;
  return encode_fast_packet(pack_identifier(full), sequence, data.data(), length, out);
}

// Reference stations after the fixed part are accepted and not read, whatever their count says:
// the position does not depend on them.
CodecStatus decode(const std::uint8_t* payload, std::size_t length, GnssPositionData& out) {
  if (const auto s = detail::check_length(payload, length, kGnssPositionFixedBytes); s != CodecStatus::kOk) {
    return s;
  }
  out.sid = payload[0];
  const auto date = static_cast<std::uint16_t>(detail::get_bits(payload, 8, 16));
  out.date_days = date > kSystemTimeMaxDays ? std::nullopt : std::optional<std::uint16_t>(date);
  out.time_s = detail::get_field(payload, 24, kTimeOfDay);
  out.latitude_deg = detail::get_field64(payload, 56, kLatitude64);
  out.longitude_deg = detail::get_field64(payload, 120, kLongitude64);
  out.altitude_m = detail::get_field64(payload, 184, kAltitude64);
  out.gnss_type = static_cast<std::uint8_t>(payload[31] & 0x0Fu);
  out.method = static_cast<GnssMethod>(payload[31] >> 4);
  out.integrity = static_cast<std::uint8_t>(payload[32] & 0x03u);
  out.satellites = payload[33] > kGnssMaxSatellites ? std::nullopt : std::optional<std::uint8_t>(payload[33]);
  out.hdop = detail::get_field(payload, 272, kDop);
  out.pdop = detail::get_field(payload, 288, kDop);
  out.geoidal_separation_m = detail::get_field(payload, 304, kGeoidalSeparation);
  return CodecStatus::kOk;
}

}  // namespace usv::can
