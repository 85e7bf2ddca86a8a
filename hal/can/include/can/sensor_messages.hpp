#pragma once
// Sensor messages. A not-available raw value decodes to nullopt; encoding nullopt writes not-available.
#include <cstdint>
#include <optional>

namespace usv::can {

// 129025, single. Latitude in [-90, 90], longitude in [-180, 180] degrees, WGS-84.
struct PositionRapid {
  std::optional<double> latitude_deg, longitude_deg;
};

// 127257, single. Yaw clockwise from true north, pitch bow up, roll starboard down.
struct Attitude {
  std::uint8_t sid = 255;
  std::optional<double> yaw_rad, pitch_rad, roll_rad;
};

// 127251, single. Positive clockwise (seen from above), i.e. the yaw rate r.
struct RateOfTurn {
  std::uint8_t sid = 255;
  std::optional<double> rate_radps;
};

// 130578, fast-packet (12 bytes). Longitudinal positive ahead, transverse positive to starboard.
struct SpeedComponents {
  std::optional<double> water_longitudinal_mps, water_transverse_mps, ground_longitudinal_mps,
      ground_transverse_mps, stern_water_mps, stern_ground_mps;
};

// canboat's DIRECTION_REFERENCE, the 2-bit reference of 127250's heading and 129026's course:
// 2 is canboat's "Error", 3 not available. Any of 0..3 is sent and decoded as it is.
inline constexpr std::uint8_t kHeadingReferenceTrue = 0;
inline constexpr std::uint8_t kHeadingReferenceMagnetic = 1;
inline constexpr std::uint8_t kHeadingReferenceError = 2;
inline constexpr std::uint8_t kHeadingReferenceNotAvailable = 3;

// 127250, single. Heading clockwise from the reference's north in [0, 2 pi] (a value within half
// a step of 2 pi is sent as 0, the same direction); deviation and variation in canboat's domain
// [-3.1415926, 3.1415926], i.e. at most 3.1415 rad in whole 1e-4 steps. Not wrapped by the codec.
struct VesselHeading {
  std::uint8_t sid = 255;
  std::optional<double> heading_rad, deviation_rad, variation_rad;
  std::uint8_t reference = kHeadingReferenceTrue;  // 0..3, else kOutOfRange
};

// 129026, single. Course over ground as 127250's heading; speed over ground in [0, 655.32] m/s.
struct CogSogRapid {
  std::uint8_t sid = 255;
  std::uint8_t cog_reference = kHeadingReferenceTrue;  // 0..3, else kOutOfRange
  std::optional<double> cog_rad, sog_mps;
};

// canboat's WATER_REFERENCE: the kind of 128259's water speed sensor (8 bits, sent as it is).
inline constexpr std::uint8_t kWaterReferencePaddleWheel = 0;
inline constexpr std::uint8_t kWaterReferencePitotTube = 1;
inline constexpr std::uint8_t kWaterReferenceDoppler = 2;
inline constexpr std::uint8_t kWaterReferenceCorrelation = 3;  // ultrasound
inline constexpr std::uint8_t kWaterReferenceElectroMagnetic = 4;

// 128259 "Speed", single. Speed through the water and over ground, each in [0, 655.32] m/s. The
// 4-bit speed direction is sent as not available and not decoded.
struct Speed {
  std::uint8_t sid = 255;
  std::optional<double> water_mps, ground_mps;
  std::uint8_t water_reference_type = kWaterReferencePaddleWheel;
};

// Proprietary single (kPgnRollRate). Positive rolling starboard down (d roll / dt).
struct RollRate {
  std::uint8_t sid = 255;
  std::optional<double> roll_rate_radps;
};

}  // namespace usv::can
