#pragma once
/// What a vessel's GNSS and IMU put on the bus for a plant state (docs/can.md): the plant's side
/// of the lock-step and hardware-in-the-loop runs and of `usv-fw --bench-loop` (it lives in
/// firmware/ so that the firmware's loop benchmark needs nothing from sim_host/;
/// sim_host/sensor_frames.hpp names it in usv::sim).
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

/// Frames for one vessel's sensors; returns how many of `out` were filled (at most kMaxSensorFrames);
/// a value the codec cannot represent is counted in encode_failures and its message left out.
inline constexpr int kMaxSensorFrames = 8;
using SensorFrames = std::array<hal::CanFrame, kMaxSensorFrames>;
int sensor_frames(const State& chi, std::uint8_t source, std::uint8_t sid, double origin_latitude_deg,
                  double origin_longitude_deg, const SensorSelection& select, std::uint8_t fast_sequence,
                  SensorFrames& out, int& encode_failures);

}  // namespace usv::fw
