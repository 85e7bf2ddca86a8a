#pragma once
// 129029 GNSS Position Data (canboat's layout, docs/can.md). A not-available raw value decodes to
// nullopt; encoding nullopt writes not-available.
#include <cstddef>
#include <cstdint>
#include <optional>

#include "can/time_messages.hpp"

namespace usv::can {

// canboat's GNS lookup (4 bits; 9..15 are sent and decoded as they are).
inline constexpr std::uint8_t kGnssTypeGps = 0;
inline constexpr std::uint8_t kGnssTypeGlonass = 1;
inline constexpr std::uint8_t kGnssTypeGpsGlonass = 2;
inline constexpr std::uint8_t kGnssTypeGpsSbas = 3;
inline constexpr std::uint8_t kGnssTypeGpsSbasGlonass = 4;
inline constexpr std::uint8_t kGnssTypeChayka = 5;
inline constexpr std::uint8_t kGnssTypeIntegrated = 6;
inline constexpr std::uint8_t kGnssTypeSurveyed = 7;
inline constexpr std::uint8_t kGnssTypeGalileo = 8;

// canboat's GNS_METHOD lookup, the kind of fix (4 bits; 9..15 are sent and decoded as they are).
enum class GnssMethod : std::uint8_t {
  kNoGnss = 0,
  kGnssFix = 1,
  kDgnssFix = 2,
  kPreciseGnss = 3,
  kRtkFixedInteger = 4,
  kRtkFloat = 5,
  kEstimated = 6,  // dead reckoning
  kManualInput = 7,
  kSimulate = 8,
};

// canboat's GNS_INTEGRITY lookup (2 bits).
inline constexpr std::uint8_t kGnssIntegrityNoChecking = 0;
inline constexpr std::uint8_t kGnssIntegritySafe = 1;
inline constexpr std::uint8_t kGnssIntegrityCaution = 2;
inline constexpr std::uint8_t kGnssIntegrityUnsafe = 3;

// The fixed part: 43 bytes (7 fast-packet frames); then 4 bytes per reference station.
inline constexpr std::size_t kGnssPositionFixedBytes = 43;
inline constexpr std::size_t kGnssReferenceStationBytes = 4;
inline constexpr std::uint8_t kGnssMaxSatellites = 252;

// 129029, fast-packet. Sent with no reference station; received, the stations after the fixed part
// are not decoded. Domains are canboat's; a value outside one is kOutOfRange, never clamped.
struct GnssPositionData {
  std::uint8_t sid = 255;
  std::optional<std::uint16_t> date_days;  // UTC days since 1970-01-01, 0..kSystemTimeMaxDays
  std::optional<double> time_s;            // UTC seconds since midnight, [0, kSystemTimeMaxS], 1e-4 s
  std::optional<double> latitude_deg;      // WGS-84, [-90, 90], 1e-16 deg
  std::optional<double> longitude_deg;     // WGS-84, [-180, 180], 1e-16 deg
  std::optional<double> altitude_m;        // above the WGS-84 ellipsoid, 1e-6 m
  std::uint8_t gnss_type = kGnssTypeGps;   // 0..15, else kOutOfRange
  GnssMethod method = GnssMethod::kNoGnss;  // 0..15, else kOutOfRange
  std::uint8_t integrity = kGnssIntegrityNoChecking;  // 0..3, else kOutOfRange
  std::optional<std::uint8_t> satellites;  // used in the solution, 0..kGnssMaxSatellites
  std::optional<double> hdop, pdop;        // [-327.67, 327.64], 0.01
  std::optional<double> geoidal_separation_m;  // geoid above the ellipsoid, 0.01 m
};

}  // namespace usv::can
