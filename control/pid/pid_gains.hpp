#pragma once

namespace usv {

/// Gains of one vessel's PID tracker (Method 2). See docs/pid.md for the structure and the tuning.
/// Rates and errors are scaled by the inertia terms inside the tracker, so these are per-unit-mass gains.
/// The defaults are the leader's tuned gains.
struct PidGains {
  double along_track_gain_ps = 0.198049;      ///< k_a: speed added per metre of along-track error (1/s)
  double max_speed_ref_mps = 1.75643;          ///< ceiling of the surge-speed reference
  double surge_kp_ps = 0.621808;               ///< surge speed P (1/s)
  double surge_ki_ps2 = 0.824376;             ///< surge speed I (1/s^2)
  double lookahead_m = 14.16;               ///< Delta of the integral line-of-sight guidance
  double los_integral_gain = 0.0592722;       ///< kappa of the integral line-of-sight guidance
  double los_integral_limit_m = 60.0;      ///< clamp of the LOS integral state
  double heading_kp_ps2 = 7.97341;            ///< heading P (1/s^2)
  double heading_kd_ps = 6.31045;             ///< yaw-rate error D (1/s)
  double heading_ki_ps3 = 0.00140178;             ///< heading I (1/s^3)
  double roll_kp_nmprad = 0.314472;           ///< roll P (N m / rad)
  double roll_kd_nmsprad = 0.182904;          ///< roll-rate D (N m s / rad)
  double roll_ki_nmprads = 1.03704;           ///< roll I (N m / (rad s))
};

/// The gains of the whole PID formation: the leader's tracker, the followers' tracker (tuned
/// apart, since a follower chases a moving slot and the leader a smooth path) and the followers'
/// slot reference.
struct PidFormationGains {
  PidGains leader;
  PidGains follower;
  double slot_acceleration_filter_s = 0.94642;  ///< followers: low-pass of the slot acceleration (s)
  /// Followers: Eq. 9 switch softened by a hysteresis (HeadingSwitchSettings::hysteresis_m; 0 = article rule).
  double heading_switch_hysteresis_m = 0.0;
  /// Followers: Eq. 9 switch softened by a blend (HeadingSwitchSettings::blend_m; 0 = none).
  double heading_switch_blend_m = 0.0;
  /// Followers: slot heading rate and acceleration from the differentiator also while the raw
  /// heading places the slot (FollowerReferenceSettings::rates_from_differentiator).
  bool slot_rates_from_differentiator = false;
};

}  // namespace usv
