#pragma once
/// The vessel's measurements as the loop sees them: the latest accepted value of each sensor with
/// its receive time, and the latest problem found in a sample (docs/firmware.md, "Sensor checks").
#include <array>
#include <cstdint>

#include "can/geodetic.hpp"
#include "can/sensor_messages.hpp"
#include "can/status_messages.hpp"
#include "common/input_bounds.hpp"
#include "firmware_config.hpp"
#include "model/vessel_types.hpp"

namespace usv::fw {

/// Plausibility limits of the measured channels; beyond them a sample is out of range. The input
/// bounds of positions and paths follow from the distance, speed and rate limits
/// (common/input_bounds.hpp, where they are defined).
struct SensorLimits {
  double max_distance_from_origin_m = bounds::kMaxDistanceFromOriginM;
  double max_speed_mps = bounds::kMaxSpeedMps;  ///< |u|, |v|, and the position jump rate
  double max_position_jump_m = 2.0;     ///< plus max_speed_mps times the time since the last fix
  double max_roll_rad = 1.0;
  double max_rate_radps = bounds::kMaxRateRadps;  ///< |p|, |r|, and the attitude jump rate
  double max_attitude_jump_rad = 0.2;   ///< plus max_rate_radps times the time since the last sample
};

enum class Sensor : std::uint8_t { kPosition, kAttitude, kRateOfTurn, kSpeed, kRollRate };
inline constexpr int kSensorCount = 5;

class SensorInputs {
 public:
  explicit SensorInputs(const FirmwareConfig& config, const SensorLimits& limits = {});

  void on_position(const can::PositionRapid& msg, std::int64_t rx_ns);
  void on_attitude(const can::Attitude& msg, std::int64_t rx_ns);
  void on_rate_of_turn(const can::RateOfTurn& msg, std::int64_t rx_ns);
  void on_speed(const can::SpeedComponents& msg, std::int64_t rx_ns);
  void on_roll_rate(const can::RollRate& msg, std::int64_t rx_ns);

  /// The state at now_ns from the latest accepted samples, and the first problem (stale beyond its
  /// timeout, or the latest sample of a sensor rejected); kNone when the state is usable.
  can::FailsafeReason assemble(std::int64_t now_ns, State& chi) const;

  /// Samples rejected since start (not finite, absent, out of range, implausible jump).
  std::uint32_t rejected() const { return rejected_; }

 private:
  struct Slot {
    bool valid = false;                 ///< an accepted sample exists
    std::int64_t accepted_ns = 0;
    can::FailsafeReason problem = can::FailsafeReason::kNone;  ///< of the latest sample
  };
  void accept(Sensor s, std::int64_t rx_ns);
  void reject(Sensor s, can::FailsafeReason why);
  double since_s(Sensor s, std::int64_t rx_ns) const;

  SensorTimeouts timeouts_;
  SensorLimits limits_;
  can::GeoOrigin origin_;
  std::array<Slot, kSensorCount> slots_{};
  double x_m_ = 0.0, y_m_ = 0.0, roll_rad_ = 0.0, yaw_rad_ = 0.0, yaw_rate_radps_ = 0.0;
  double surge_mps_ = 0.0, sway_mps_ = 0.0, roll_rate_radps_ = 0.0;
  std::uint32_t rejected_ = 0;
};

}  // namespace usv::fw
