// 126992 System Time (canboat's layout): B0 SID; B1 bits 0-3 source, 4-7 reserved; B2-3 date u16
// days since 1970-01-01; B4-7 time u32 0.0001 s since midnight.
#include <cmath>

#include "can/codec.hpp"
#include "can/pgn.hpp"
#include "field_io.hpp"

namespace usv::can {
namespace {

using detail::FieldSpec;
constexpr FieldSpec kTimeOfDay{kSystemTimeResolutionS, 32, false, 0.0, kSystemTimeMaxS};
constexpr std::uint64_t kDateNotAvailable = 0xFFFF;
constexpr std::int64_t kNsPerDay = 86'400'000'000'000;
constexpr std::int64_t kNsPerTick = 100'000;  // 1e-4 s

}  // namespace

CodecStatus encode(const SystemTime& msg, const Identifier& id, hal::CanFrame& out) {
  detail::SingleFrame f;
  detail::FieldWriter w(f.data.data());
  w.put_raw(0, 8, msg.sid);
  w.put_checked(8, 4, msg.source);  // bits 12-15 stay reserved (1)
  if (msg.date_days && *msg.date_days > kSystemTimeMaxDays) w.fail(CodecStatus::kOutOfRange);
  w.put_raw(16, 16, msg.date_days ? *msg.date_days : kDateNotAvailable);
  w.put(32, kTimeOfDay, msg.time_s);
  return detail::finish_single(w, f, id, kPgnSystemTime, out);
}

CodecStatus decode(const std::uint8_t* payload, std::size_t length, SystemTime& out) {
  if (const auto s = detail::check_length(payload, length, 8); s != CodecStatus::kOk) return s;
  out.sid = payload[0];
  out.source = static_cast<std::uint8_t>(payload[1] & 0x0Fu);
  const auto date = static_cast<std::uint16_t>(detail::get_bits(payload, 16, 16));
  out.date_days = date > kSystemTimeMaxDays ? std::nullopt : std::optional<std::uint16_t>(date);
  out.time_s = detail::get_field(payload, 32, kTimeOfDay);
  return CodecStatus::kOk;
}

CodecStatus system_time_to_unix_ns(const SystemTime& msg, std::int64_t& unix_ns) {
  if (!msg.date_days || !msg.time_s) return CodecStatus::kOutOfRange;
  if (!std::isfinite(*msg.time_s)) return CodecStatus::kNotFinite;
  if (*msg.date_days > kSystemTimeMaxDays || *msg.time_s < 0.0 || *msg.time_s > kSystemTimeMaxS) {
    return CodecStatus::kOutOfRange;
  }
  const std::int64_t ticks = std::llround(*msg.time_s / kSystemTimeResolutionS);
  unix_ns = static_cast<std::int64_t>(*msg.date_days) * kNsPerDay + ticks * kNsPerTick;
  return CodecStatus::kOk;
}

CodecStatus system_time_from_unix_ns(std::int64_t unix_ns, SystemTime& msg) {
  if (unix_ns < 0 || unix_ns / kNsPerDay > kSystemTimeMaxDays) return CodecStatus::kOutOfRange;
  const std::int64_t day = unix_ns / kNsPerDay;
  const std::int64_t ticks = (unix_ns % kNsPerDay) / kNsPerTick;
  msg.date_days = static_cast<std::uint16_t>(day);
  msg.time_s = static_cast<double>(ticks) * kSystemTimeResolutionS;
  return CodecStatus::kOk;
}

}  // namespace usv::can
