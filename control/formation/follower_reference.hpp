#pragma once
#include <Eigen/Core>

#include "formation/formation_geometry.hpp"
#include "formation/heading_switch.hpp"
#include "formation/tracking_differentiator.hpp"
#include "model/vessel_types.hpp"

namespace usv {

/// What a follower knows of the leader at one control step.
struct LeaderObservation {
  State state = State::Zero();       ///< leader state chi_l (measured or assumed)
  State state_rate = State::Zero();  ///< chi_l' = f(chi_l, tau_l, d_hat_l), for the acceleration
  double distance_to_desired_m = 0.0;  ///< |Y_l - Y_ld|, drives the switching rule (Eq. 9)
};

/// Settings of a follower's reference.
struct FollowerReferenceSettings {
  Eigen::Vector2d offset_body_m = Eigen::Vector2d::Zero();  ///< L_j in the leader's body frame
  double td_speed_factor_radps = 1.0;                        ///< alpha of the tracking differentiator
  double td_trigger_m = 0.1;                                 ///< beta of Eq. 9
  double td_hysteresis_m = 0.0;  ///< HeadingSwitchSettings::hysteresis_m (0: the article's rule)
  double td_blend_m = 0.0;       ///< HeadingSwitchSettings::blend_m (0: no ramp)
  /// Heading rate and acceleration of the slot from the differentiator even while the raw heading
  /// places it (false: the measured r and r', as Eq. 9 reads). The measured r' carries every yaw
  /// input increment of the leader, |L| r' of it reaching the slot's acceleration.
  bool rates_from_differentiator = false;
  double step_s = 0.1;                                       ///< control period h
  /// Time constant of the two cascaded first-order low-pass filters on the slot acceleration
  /// (0: none). The leader's measured acceleration jumps with every input increment; without a
  /// filter those jumps reach the follower's course rate and yaw feed-forward.
  double acceleration_filter_s = 0.0;
};

/// A follower's slot Y_jd = Y_l + R(psi) L_j, with psi the leader's heading smoothed by the
/// tracking differentiator while the leader is outside the beta band and the raw heading inside
/// (Eq. 9; softened by the hysteresis or the blend of HeadingSwitch when their widths are set).
class FollowerReference {
 public:
  explicit FollowerReference(const FollowerReferenceSettings& settings);

  /// Starts the differentiator at the leader's heading with zero rate.
  void reset(double leader_heading_rad);

  /// The slot kinematics at this step; advances the differentiator by one step.
  PathKinematics step(const LeaderObservation& leader);

  /// Whether the last step used the smoothed heading (with a weight above zero).
  bool used_smoothed_heading() const { return smoothed_weight_ > 0.0; }
  /// The weight in [0, 1] of the smoothed heading at the last step (1 = smoothed only).
  double smoothed_heading_weight() const { return smoothed_weight_; }

  const FollowerReferenceSettings& settings() const { return settings_; }
  /// A changed slot (a formation change): the next step() places the follower there.
  void set_offset(const Eigen::Vector2d& offset_body_m) { settings_.offset_body_m = offset_body_m; }

 private:
  FollowerReferenceSettings settings_;
  TrackingDifferentiator differentiator_;
  HeadingSwitch switch_;
  double smoothed_weight_ = 0.0;
  bool filter_started_ = false;
  Eigen::Vector2d acc_stage1_mps2_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d acc_stage2_mps2_ = Eigen::Vector2d::Zero();
};

}  // namespace usv
