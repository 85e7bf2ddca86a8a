#pragma once

namespace usv {

/// Gains of one vessel's PID tracker (Method 2). See docs/pid.md for the structure and the tuning.
/// Rates and errors are scaled by the inertia terms inside the tracker, so these are per-unit-mass gains.
/// The defaults are the leader's tuned gains (usv-sim tune-pid, docs/pid.md).
struct PidGains {
  double along_track_gain_ps = 0.178351;  ///< k_a: speed added per metre of along-track error (1/s)
  double max_speed_ref_mps = 2.08749;     ///< ceiling of the surge-speed reference
  double surge_kp_ps = 0.747792;          ///< surge speed P (1/s)
  double surge_ki_ps2 = 1.10309;          ///< surge speed I (1/s^2)
  double lookahead_m = 7.5362;            ///< Delta of the integral line-of-sight guidance
  double los_integral_gain = 0.0195908;   ///< kappa of the integral line-of-sight guidance
  double los_integral_limit_m = 60.0;     ///< clamp of the LOS integral state
  double heading_kp_ps2 = 5.20072;        ///< heading P (1/s^2)
  double heading_kd_ps = 17.5469;         ///< yaw-rate error D (1/s)
  double heading_ki_ps3 = 0.00199446;     ///< heading I (1/s^3)
  double roll_kp_nmprad = 0.612599;       ///< roll P (N m / rad)
  double roll_kd_nmsprad = 0.149765;      ///< roll-rate D (N m s / rad)
  double roll_ki_nmprads = 1.82289;       ///< roll I (N m / (rad s))
};

/// The followers' tuned tracker gains: a follower chases a slot that moves with the leader's
/// measured pose, so it wants a stiffer heading loop and a faster along-track catch-up.
inline constexpr PidGains kFollowerPidGains{
    .along_track_gain_ps = 0.563133,
    .max_speed_ref_mps = 3.96565,
    .surge_kp_ps = 0.436636,
    .surge_ki_ps2 = 3.61589,
    .lookahead_m = 8.40469,
    .los_integral_gain = 0.0162515,
    .los_integral_limit_m = 60.0,
    .heading_kp_ps2 = 22.7715,
    .heading_kd_ps = 23.4879,
    .heading_ki_ps3 = 0.001283,
    .roll_kp_nmprad = 0.140222,
    .roll_kd_nmsprad = 0.0679684,
    .roll_ki_nmprads = 0.424414,
};

/// The gains of the whole PID formation: the leader's tracker, the followers' tracker (tuned
/// apart) and the followers' slot reference (docs/pid.md, "The Eq. 9 switch for Method 2").
struct PidFormationGains {
  PidGains leader;
  PidGains follower = kFollowerPidGains;
  double slot_acceleration_filter_s = 0.248112;  ///< followers: low-pass of the slot acceleration (s)
  /// Followers: Eq. 9 switch softened by a hysteresis (HeadingSwitchSettings::hysteresis_m; 0 = none).
  double heading_switch_hysteresis_m = 0.0;
  /// Followers: Eq. 9 switch softened by a blend (HeadingSwitchSettings::blend_m; 0 = none).
  double heading_switch_blend_m = 3.96833;
  /// Followers: slot heading rate and acceleration from the differentiator also while the raw
  /// heading places the slot (FollowerReferenceSettings::rates_from_differentiator).
  bool slot_rates_from_differentiator = true;
};

}  // namespace usv
