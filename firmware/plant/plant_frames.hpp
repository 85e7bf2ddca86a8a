#pragma once
/// What a vessel's GNSS and IMU put on the bus for a plant state (docs/can.md): the frames that
/// the plant bus adapter (plant_bus.hpp) sends for lock-step, HIL and `usv-fw --bench-loop`.
#include <array>
#include <cstdint>

#include "can/codec.hpp"
#include "model/vessel_types.hpp"

namespace usv::fw {

/// Which sensor messages to send this time (outages leave some out).
struct SensorSelection {
  bool position = true;
  bool attitude = true;
  bool rate_of_turn = true;
  bool speed = true;
  bool roll_rate = true;
  bool not_available = false;  ///< position and attitude fields sent as not-available
};

/// The values a vessel's sensors report for a plant state, before the codec quantizes them.
struct SensorValues {
  double latitude_deg = 0.0, longitude_deg = 0.0;  ///< 129025
  double yaw_rad = 0.0, roll_rad = 0.0;            ///< 127257 (yaw wrapped to [-pi, pi))
  double rate_of_turn_radps = 0.0;                 ///< 127251: the heading rate r cos(phi)
  double roll_rate_radps = 0.0;                    ///< 0xFF10
  double surge_mps = 0.0, sway_mps = 0.0;          ///< 130578, water- and ground-referenced alike
};
SensorValues sensor_values(const State& chi, double origin_latitude_deg, double origin_longitude_deg);

/// Frames for one vessel's sensors; returns how many of `out` were filled (at most kMaxSensorFrames);
/// a value the codec cannot represent is counted in encode_failures and its message left out.
inline constexpr int kMaxSensorFrames = 8;
using SensorFrames = std::array<hal::CanFrame, kMaxSensorFrames>;
int sensor_frames(const SensorValues& values, std::uint8_t source, std::uint8_t sid, const SensorSelection& select,
                  std::uint8_t fast_sequence, SensorFrames& out, int& encode_failures);

}  // namespace usv::fw
