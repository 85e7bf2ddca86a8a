#pragma once
/// The scalar measurements the estimator fuses: one value of one kind at its measurement time.
#include <array>
#include <cstddef>
#include <cstdint>

namespace usv::est {

/// Kinds of scalar measurement, with their NMEA 2000 source. Values are pinned (they index the
/// settings and counters and may be logged): never renumber, only append.
enum class MeasurementKind : std::uint8_t {
  kPositionNorth = 0,     ///< x (m), GNSS 129025/129029, already in the local frame
  kPositionEast = 1,      ///< y (m), GNSS
  kHeading = 2,           ///< psi (rad), 127250; innovation wrapped
  kAttitudeRoll = 3,      ///< phi (rad), 127257
  kAttitudeYaw = 4,       ///< psi (rad), 127257; innovation wrapped
  kRateOfTurn = 5,        ///< psi' + b_r = r cos(phi) + b_r (rad/s), 127251
  kRollRate = 6,          ///< p + b_p (rad/s), proprietary roll-rate frame
  kSpeedOverGround = 7,   ///< |[x', y']| (m/s), 129026
  kCourseOverGround = 8,  ///< atan2(y', x') (rad), 129026; wrapped; not fused below cog_min_speed_mps
  kSpeedThroughWater = 9, ///< u (m/s), 128259 (optional)
  kLogSurge = 10,         ///< u (m/s), two-axis log 130578 (optional)
  kLogSway = 11,          ///< v (m/s), two-axis log 130578 (optional)
};
inline constexpr int kMeasurementKindCount = 12;

/// The kind's name in logs and metrics.json.
constexpr const char* kind_name(MeasurementKind kind) {
  constexpr std::array<const char*, kMeasurementKindCount> kNames = {
      "position_north", "position_east", "heading",          "attitude_roll",       "attitude_yaw", "rate_of_turn",
      "roll_rate",      "sog",           "cog",              "speed_through_water", "log_surge",    "log_sway"};
  const auto i = static_cast<std::size_t>(kind);
  const char* name = "unknown";
  if (i < kNames.size()) name = kNames[i];
  return name;
}

/// Index of a kind in per-kind arrays.
constexpr int kind_index(MeasurementKind kind) { return static_cast<int>(kind); }

/// True for the kinds whose value is an angle (their innovation is wrapped to (-pi, pi]).
constexpr bool is_angle_kind(MeasurementKind kind) {
  return kind == MeasurementKind::kHeading || kind == MeasurementKind::kAttitudeYaw ||
         kind == MeasurementKind::kCourseOverGround;
}

/// True for the kinds that observe position or velocity (GNSS position, SOG, COG, speed through
/// water, log): without them the estimator dead-reckons.
constexpr bool observes_velocity(MeasurementKind kind) {
  return kind == MeasurementKind::kPositionNorth || kind == MeasurementKind::kPositionEast ||
         kind == MeasurementKind::kSpeedOverGround || kind == MeasurementKind::kCourseOverGround ||
         kind == MeasurementKind::kSpeedThroughWater || kind == MeasurementKind::kLogSurge ||
         kind == MeasurementKind::kLogSway;
}

/// One scalar measurement as the caller hands it to the estimator.
struct Measurement {
  MeasurementKind kind = MeasurementKind::kPositionNorth;
  /// Time the value refers to (s, the estimator's clock): receive time minus the sensor's latency.
  double time_s = 0.0;
  /// The value, in the kind's unit (m, rad, m/s or rad/s).
  double value = 0.0;
  /// Noise variance of the value (unit^2), > 0. For COG the estimator adds the velocity-noise
  /// term (cog_velocity_sigma_mps / speed)^2 itself (docs/estimation.md).
  double variance = 0.0;
};

}  // namespace usv::est
