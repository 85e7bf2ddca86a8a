#pragma once
/// 126992 System Time: the GNSS (or other) UTC time a vessel's bus carries (docs/can.md), and
/// its conversion to and from nanoseconds since the Unix epoch.
#include <cstdint>
#include <optional>

#include "can/codec_status.hpp"

namespace usv::can {

/// canboat's SYSTEM_TIME lookup (4 bits; the values 6..15 are sent and decoded as they are).
inline constexpr std::uint8_t kTimeSourceGps = 0;
inline constexpr std::uint8_t kTimeSourceGlonass = 1;
inline constexpr std::uint8_t kTimeSourceRadioStation = 2;
inline constexpr std::uint8_t kTimeSourceLocalCesium = 3;
inline constexpr std::uint8_t kTimeSourceLocalRubidium = 4;
inline constexpr std::uint8_t kTimeSourceLocalCrystal = 5;

/// The date field's last usable day (raw 65532, the top three are reserved): 2149-06-03.
inline constexpr std::uint16_t kSystemTimeMaxDays = 65532;
/// Time of day in [0, 86401] s, canboat's RangeMax: room for a leap second (23:59:60.x).
inline constexpr double kSystemTimeMaxS = 86401.0;
inline constexpr double kSystemTimeResolutionS = 1e-4;

/// 126992, single. Date and time are UTC.
struct SystemTime {
  std::uint8_t sid = 255;
  std::uint8_t source = kTimeSourceGps;  ///< 4 bits, 0..15 (else kOutOfRange)
  std::optional<std::uint16_t> date_days;  ///< days since 1970-01-01, 0..kSystemTimeMaxDays
  std::optional<double> time_s;            ///< seconds since midnight, [0, kSystemTimeMaxS], 1e-4 s steps
};

/// Nanoseconds since 1970-01-01T00:00:00 UTC (POSIX time: no leap seconds) of the message's date
/// and time: date_days * 86400 s + time_s, the time rounded to its 100 us tick. A leap second's
/// time (86400 s and above) lands on the next day's first second, as POSIX time has it.
/// kOutOfRange (unix_ns untouched) when the date or the time is not available, the date is above
/// kSystemTimeMaxDays or the time outside [0, kSystemTimeMaxS]; kNotFinite for a NaN time.
CodecStatus system_time_to_unix_ns(const SystemTime& msg, std::int64_t& unix_ns);

/// The date and time of a POSIX time: the 100 us tick at or before it (floored, never rounded
/// into the next day). sid and source are left as they are. kOutOfRange (msg untouched) before
/// 1970-01-01 or after the last tick of day kSystemTimeMaxDays.
CodecStatus system_time_from_unix_ns(std::int64_t unix_ns, SystemTime& msg);

}  // namespace usv::can
