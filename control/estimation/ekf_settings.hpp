#pragma once
/// Settings of the onboard estimator (docs/estimation.md, "Settings"), with their defaults.
#include <array>

#include "estimation/measurement.hpp"

namespace usv::est {

/// The process noise: what the process model cannot predict.
///  - White force noise (PSDs), entering the velocity rows divided by the inertia terms m11 ..
///    m44: unmodelled forces and the fast part of the error of the disturbance observer's d_hat.
///  - The slow part of d_hat's surge and sway error e = d - d_hat as the consider states e_u,
///    e_v (never estimated: the filter does not estimate the current, docs/estimation.md): a
///    first-order Gauss-Markov process of stationary sigma and correlation time while the
///    observer runs (on case 1 with the true velocities d_hat's error is 1.8 N and 1.4 N RMS,
///    1.5 s; on the filter's velocities it is larger: 3 N and 2.5 N make the NEES of the
///    observer-driven Monte Carlo runs consistent, docs/estimation.md), and a random walk while
///    the observer holds its estimate (dead reckoning): the disturbance drifting away from the
///    held value (the article's d_u changes at 1.4 N/s RMS, d_v at 0.44 N/s).
///  - Larger white roll and yaw moments while the observer holds: its held d_p, d_r drift too.
///  - Random walks of the gyro biases.
///  - The GNSS position error's slow part as the consider states w_x, w_y: a first-order
///    Gauss-Markov process of stationary sigma and correlation time per axis, as the receiver
///    declares it (0: the receiver's error is white, as the estimator's bench assumes).
struct ProcessNoise {
  double surge_force_psd_n2s = 1.0;          ///< white surge force (N^2 s = N^2 / Hz)
  double sway_force_psd_n2s = 1.0;           ///< white sway force (N^2 s)
  double roll_moment_psd_n2m2s = 0.0025;     ///< white roll moment ((N m)^2 s)
  double yaw_moment_psd_n2m2s = 0.36;        ///< white yaw moment, d_hat_r's error included ((N m)^2 s)
  double surge_error_sigma_n = 3.0;          ///< e_u while the observer runs: stationary sigma (N)
  double sway_error_sigma_n = 2.5;           ///< e_v while the observer runs: stationary sigma (N)
  double force_error_time_s = 1.5;           ///< their correlation time (s)
  double surge_held_drift_psd_n2ps = 10.0;   ///< e_u while the observer holds: random walk (N^2 / s)
  double sway_held_drift_psd_n2ps = 1.0;     ///< e_v while the observer holds (N^2 / s)
  /// The white roll and yaw moments while the observer holds (dead reckoning): its held d_p and
  /// d_r drift away from the true moments, and roll and yaw, still measured by the attitude
  /// sensor and the gyros, must be free to follow them ((N m)^2 s).
  double roll_moment_held_psd_n2m2s = 0.1;
  double yaw_moment_held_psd_n2m2s = 3.0;
  double roll_gyro_bias_psd_rad2ps3 = 1e-8;  ///< random walk of b_p ((rad/s)^2 / s)
  double yaw_gyro_bias_psd_rad2ps3 = 1e-8;   ///< random walk of b_r ((rad/s)^2 / s)
  double position_psd_m2ps = 0.0;            ///< kinematic model error on x and y (m^2 / s)
  double gnss_wander_sigma_m = 0.0;          ///< w_x, w_y: stationary sigma per axis (m)
  double gnss_wander_time_s = 60.0;          ///< their correlation time (s)
};

/// The rates' sigmas apply when no gyro has been seen; a rate taken from its gyro gets the gyro
/// bias's and the sample's variance instead, correlated with the bias (docs/estimation.md).
struct InitialSigmas {
  double position_m = 0.5;
  double roll_rad = 0.05;
  double heading_rad = 0.05;
  double surge_mps = 0.5;
  double sway_mps = 0.5;
  double roll_rate_radps = 0.05;
  double yaw_rate_radps = 0.05;
  double gyro_bias_radps = 0.01;  ///< both gyros (0.57 deg/s: "tenths of a degree per second")
};

/// Per measurement kind: the gate, the reaction to a run of rejections, and health.
struct SensorSettings {
  /// Chi-square threshold of the normalized innovation squared (1 degree of freedom).
  /// 15.137 is the 99.99 % quantile (3.89 sigma): one good measurement in 10^4 is rejected.
  double gate_nis = 15.137;
  /// After this many consecutive gate rejections of the kind, the state it measures is reset to
  /// the measurement (0: never; SOG and COG measure no single state and are never reset).
  int reset_after_rejections = 10;
  /// Variance of that state after such a reset (unit^2 of the state).
  double reset_variance = 1.0;
  /// Health: the estimate is unhealthy when this kind has not been fused for timeout_s.
  bool required = false;
  double timeout_s = 1.0;
};

/// The defaults of every kind, indexed by kind_index().
constexpr std::array<SensorSettings, kMeasurementKindCount> default_sensor_settings() {
  std::array<SensorSettings, kMeasurementKindCount> s{};
  const auto set = [&s](MeasurementKind kind, int reset_after, double reset_variance, bool required,
                        double timeout_s) {
    SensorSettings& k = s[static_cast<std::size_t>(kind_index(kind))];
    k.reset_after_rejections = reset_after;
    k.reset_variance = reset_variance;
    k.required = required;
    k.timeout_s = timeout_s;
  };
  set(MeasurementKind::kPositionNorth, 10, 1.0, true, 10.0);   // (1 m)^2
  set(MeasurementKind::kPositionEast, 10, 1.0, true, 10.0);
  set(MeasurementKind::kHeading, 10, 0.01, true, 2.0);         // (0.1 rad)^2
  set(MeasurementKind::kAttitudeRoll, 10, 0.0025, true, 2.0);  // (0.05 rad)^2
  set(MeasurementKind::kAttitudeYaw, 10, 0.01, false, 2.0);
  set(MeasurementKind::kRateOfTurn, 20, 1e-4, true, 2.0);      // bias (0.01 rad/s)^2
  set(MeasurementKind::kRollRate, 20, 1e-4, true, 2.0);
  set(MeasurementKind::kSpeedOverGround, 0, 0.0, false, 2.0);
  set(MeasurementKind::kCourseOverGround, 0, 0.0, false, 2.0);
  set(MeasurementKind::kSpeedThroughWater, 10, 0.25, false, 2.0);  // (0.5 m/s)^2
  set(MeasurementKind::kLogSurge, 10, 0.25, false, 2.0);
  set(MeasurementKind::kLogSway, 10, 0.25, false, 2.0);
  return s;
}

/// Everything the estimator is configured by.
struct EkfSettings {
  /// The fusion horizon runs this far behind the present: the largest sensor latency accepted
  /// (s). A measurement older than the horizon is refused (counted as too old).
  double fusion_delay_s = 0.1;
  /// A measurement more than this ahead of the present is refused (s).
  double max_future_s = 0.2;
  /// Longest step() accepted (s).
  double max_step_s = 0.2;
  /// Longest integration substep of the process model (s); roll is a 5.8 rad/s mode.
  double max_substep_s = 0.01;
  /// COG is not fused below this predicted ground speed (m/s): its direction is noise there.
  double cog_min_speed_mps = 0.2;
  /// Velocity noise of the GNSS receiver (m/s, 1 sigma per axis): COG's variance gains
  /// (cog_velocity_sigma_mps / speed)^2.
  double cog_velocity_sigma_mps = 0.05;
  /// SOG is not fused below this predicted ground speed (m/s): |v| is not Gaussian near zero.
  double sog_min_speed_mps = 0.1;
  /// Health: unhealthy when the position 1-sigma (semi-major axis) exceeds this (m).
  double position_sigma_limit_m = 0.5;
  /// Health: dead reckoning once no position or velocity measurement has been fused for this
  /// long (s): five GNSS fixes at 10 Hz.
  double dead_reckoning_after_s = 0.5;
  /// The process model keeps its held-observer noise (ProcessNoise's *_held_* terms) this long
  /// after the dead reckoning ends (s): the disturbance observer, re-anchored at the corrected
  /// velocities, needs a few seconds to bring d_hat back, and meanwhile d_hat's error is no
  /// smaller than while it held (measured: the roll channel diverges after a 30 s outage with 0).
  double held_noise_after_s = 5.0;
  ProcessNoise process_noise{};
  InitialSigmas initial{};
  std::array<SensorSettings, kMeasurementKindCount> sensors = default_sensor_settings();

  SensorSettings& sensor(MeasurementKind kind) { return sensors[static_cast<std::size_t>(kind_index(kind))]; }
  const SensorSettings& sensor(MeasurementKind kind) const {
    return sensors[static_cast<std::size_t>(kind_index(kind))];
  }
};

}  // namespace usv::est
