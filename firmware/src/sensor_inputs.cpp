#include "sensor_inputs.hpp"

#include <cmath>

#include "common/angles.hpp"

namespace usv::fw {

namespace {
using can::FailsafeReason;

bool present_and_finite(const std::optional<double>& v) { return v.has_value() && std::isfinite(*v); }
}  // namespace

SensorInputs::SensorInputs(const FirmwareConfig& config, const SensorLimits& limits)
    : timeouts_(config.timeouts), limits_(limits) {
  origin_.latitude_deg = config.origin_latitude_deg;
  origin_.longitude_deg = config.origin_longitude_deg;
}

void SensorInputs::accept(Sensor s, std::int64_t rx_ns) {
  Slot& slot = slots_[static_cast<std::size_t>(s)];
  slot.valid = true;
  slot.accepted_ns = rx_ns;
  slot.problem = FailsafeReason::kNone;
}

void SensorInputs::reject(Sensor s, FailsafeReason why) {
  slots_[static_cast<std::size_t>(s)].problem = why;
  ++rejected_;
}

double SensorInputs::since_s(Sensor s, std::int64_t rx_ns) const {
  const Slot& slot = slots_[static_cast<std::size_t>(s)];
  return slot.valid ? 1e-9 * static_cast<double>(rx_ns - slot.accepted_ns) : 1e9;
}

void SensorInputs::on_position(const can::PositionRapid& msg, std::int64_t rx_ns) {
  // An absent field is what a sensor sends when it has no valid value: treated like NaN.
  if (!present_and_finite(msg.latitude_deg) || !present_and_finite(msg.longitude_deg)) {
    reject(Sensor::kPosition, FailsafeReason::kSensorNotFinite);
    return;
  }
  double x = 0.0;
  double y = 0.0;
  can::geodetic_to_local(origin_, *msg.latitude_deg, *msg.longitude_deg, x, y);
  const double jump_m = std::hypot(x - x_m_, y - y_m_);
  const double allowed_m =
      limits_.max_position_jump_m + limits_.max_speed_mps * since_s(Sensor::kPosition, rx_ns);
  if (!std::isfinite(x) || !std::isfinite(y) || std::hypot(x, y) > limits_.max_distance_from_origin_m ||
      (slots_[static_cast<std::size_t>(Sensor::kPosition)].valid && jump_m > allowed_m)) {
    reject(Sensor::kPosition, FailsafeReason::kSensorOutOfRange);
    return;
  }
  x_m_ = x;
  y_m_ = y;
  accept(Sensor::kPosition, rx_ns);
}

void SensorInputs::on_attitude(const can::Attitude& msg, std::int64_t rx_ns) {
  if (!present_and_finite(msg.yaw_rad) || !present_and_finite(msg.roll_rad)) {
    reject(Sensor::kAttitude, FailsafeReason::kSensorNotFinite);
    return;
  }
  const double allowed = limits_.max_attitude_jump_rad + limits_.max_rate_radps * since_s(Sensor::kAttitude, rx_ns);
  const bool had = slots_[static_cast<std::size_t>(Sensor::kAttitude)].valid;
  if (std::abs(*msg.roll_rad) > limits_.max_roll_rad ||
      (had && (std::abs(wrap_angle_rad(*msg.yaw_rad - yaw_rad_)) > allowed ||
               std::abs(*msg.roll_rad - roll_rad_) > allowed))) {
    reject(Sensor::kAttitude, FailsafeReason::kSensorOutOfRange);
    return;
  }
  // Keep the heading continuous across +-pi so the controller sees no 2 pi jumps.
  yaw_rad_ = had ? unwrap_near_rad(*msg.yaw_rad, yaw_rad_) : *msg.yaw_rad;
  roll_rad_ = *msg.roll_rad;
  accept(Sensor::kAttitude, rx_ns);
}

void SensorInputs::on_rate_of_turn(const can::RateOfTurn& msg, std::int64_t rx_ns) {
  if (!present_and_finite(msg.rate_radps)) {
    reject(Sensor::kRateOfTurn, FailsafeReason::kSensorNotFinite);
    return;
  }
  if (std::abs(*msg.rate_radps) > limits_.max_rate_radps) {
    reject(Sensor::kRateOfTurn, FailsafeReason::kSensorOutOfRange);
    return;
  }
  yaw_rate_radps_ = *msg.rate_radps;
  accept(Sensor::kRateOfTurn, rx_ns);
}

void SensorInputs::on_speed(const can::SpeedComponents& msg, std::int64_t rx_ns) {
  // The model's u, v are through the water; the current is part of the estimated disturbance.
  if (!present_and_finite(msg.water_longitudinal_mps) || !present_and_finite(msg.water_transverse_mps)) {
    reject(Sensor::kSpeed, FailsafeReason::kSensorNotFinite);
    return;
  }
  if (std::abs(*msg.water_longitudinal_mps) > limits_.max_speed_mps ||
      std::abs(*msg.water_transverse_mps) > limits_.max_speed_mps) {
    reject(Sensor::kSpeed, FailsafeReason::kSensorOutOfRange);
    return;
  }
  surge_mps_ = *msg.water_longitudinal_mps;
  sway_mps_ = *msg.water_transverse_mps;
  accept(Sensor::kSpeed, rx_ns);
}

void SensorInputs::on_roll_rate(const can::RollRate& msg, std::int64_t rx_ns) {
  if (!present_and_finite(msg.roll_rate_radps)) {
    reject(Sensor::kRollRate, FailsafeReason::kSensorNotFinite);
    return;
  }
  if (std::abs(*msg.roll_rate_radps) > limits_.max_rate_radps) {
    reject(Sensor::kRollRate, FailsafeReason::kSensorOutOfRange);
    return;
  }
  roll_rate_radps_ = *msg.roll_rate_radps;
  accept(Sensor::kRollRate, rx_ns);
}

can::FailsafeReason SensorInputs::assemble(std::int64_t now_ns, State& chi) const {
  struct FreshnessCheck {
    Sensor sensor;
    double timeout_s;
    FailsafeReason stale;
  };
  const std::array<FreshnessCheck, kSensorCount> checks = {
      {{Sensor::kPosition, timeouts_.position_s, FailsafeReason::kPositionStale},
       {Sensor::kAttitude, timeouts_.attitude_s, FailsafeReason::kAttitudeStale},
       {Sensor::kRateOfTurn, timeouts_.rate_of_turn_s, FailsafeReason::kRateOfTurnStale},
       {Sensor::kSpeed, timeouts_.speed_s, FailsafeReason::kSpeedStale},
       {Sensor::kRollRate, timeouts_.roll_rate_s, FailsafeReason::kRollRateStale}}};
  for (const FreshnessCheck& c : checks) {
    const Slot& slot = slots_[static_cast<std::size_t>(c.sensor)];
    if (slot.problem != FailsafeReason::kNone) return slot.problem;
    // In integer nanoseconds, so a sample exactly one timeout old is still fresh.
    if (!slot.valid || now_ns - slot.accepted_ns > static_cast<std::int64_t>(std::llround(c.timeout_s * 1e9))) {
      return c.stale;
    }
  }
  // 127251 carries the heading rate psi' = r cos(phi) (docs/can.md); the model needs body r.
  chi << x_m_, y_m_, roll_rad_, yaw_rad_, surge_mps_, sway_mps_, roll_rate_radps_, yaw_rate_radps_ / std::cos(roll_rad_);
  return FailsafeReason::kNone;
}

}  // namespace usv::fw
