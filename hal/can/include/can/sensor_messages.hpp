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

// Proprietary single (kPgnRollRate). Positive rolling starboard down (d roll / dt).
struct RollRate {
  std::uint8_t sid = 255;
  std::optional<double> roll_rate_radps;
};

}  // namespace usv::can
