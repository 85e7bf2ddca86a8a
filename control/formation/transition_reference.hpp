#pragma once
#include <Eigen/Core>

#include "formation/path_kinematics.hpp"
#include "formation/trapezoid_profile.hpp"

namespace usv {

/// Settings of the feasible transition reference (paper.md section 9b, point 10; docs/mpc.md).
struct TransitionSettings {
  double trigger_distance_m = 2.0;      ///< switched on when the vessel is farther than this from its desired point
  double closing_speed_mps = 0.8;       ///< largest |D'|
  double closing_accel_mps2 = 0.2;      ///< largest |D''|
  double min_along_speed_fraction = 0.4;  ///< when ahead of the slot, never ask for less than this of the nominal speed
};

/// A reference that starts at the vessel and merges with the true desired trajectory:
///   ref(t) = true(t) + n D(t - t_on),
/// n the unit vector from the true desired point to the vessel at switch-on, and D a trapezoidal
/// profile from the initial distance to 0 (|D'| <= closing speed, |D''| <= closing acceleration,
/// D'(0) = 0, ending with D = D' = 0). Its velocity differs from the true one by at most the
/// closing speed, so a reference built from it respects the vessel's speed during the transient.
class TransitionReference {
 public:
  explicit TransitionReference(const TransitionSettings& settings = {}) : settings_(settings) {}

  /// Starts a transition at t_s for a vessel at vessel_pos_m whose true desired point is
  /// `desired`; nominal_vel_mps is the formation's nominal velocity (for the ahead-of-slot cap).
  void start(double t_s, const Eigen::Vector2d& vessel_pos_m, const PathKinematics& desired,
             const Eigen::Vector2d& nominal_vel_mps);

  /// True while t_s is within the profile. A time before the switch-on (a mission clock that
  /// went back, e.g. after a follower read a corrupted broadcast time) is outside it too, so one
  /// bad time cannot hold a vessel on a profile that is not defined there.
  bool active(double t_s) const { return started_ && t_s >= t_on_s_ && t_s < t_on_s_ + duration_s_; }

  /// The reference at t_s for the true desired kinematics there (the true one once finished).
  PathKinematics apply(double t_s, const PathKinematics& desired) const;

  /// Offset profile D, D', D'' at time tau_s after switch-on.
  void profile(double tau_s, double& d_m, double& d_rate_mps, double& d_accel_mps2) const;

  const TransitionSettings& settings() const { return settings_; }
  int activations() const { return activations_; }
  double duration_s() const { return duration_s_; }

 private:
  TransitionSettings settings_;
  bool started_ = false;
  int activations_ = 0;
  double t_on_s_ = 0.0;
  double distance0_m_ = 0.0;
  TrapezoidProfile profile_;
  double duration_s_ = 0.0;
  Eigen::Vector2d direction_ = Eigen::Vector2d::Zero();
};

}  // namespace usv
