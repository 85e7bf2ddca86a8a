#include "formation/follower_reference.hpp"

#include <cmath>

#include "common/angles.hpp"

namespace usv {

FollowerReference::FollowerReference(const FollowerReferenceSettings& settings)
    : settings_(settings),
      differentiator_(settings.td_speed_factor_radps, settings.step_s),
      switch_(HeadingSwitchSettings{settings.td_trigger_m, settings.td_hysteresis_m, settings.td_blend_m}) {}

void FollowerReference::reset(double leader_heading_rad) {
  differentiator_.reset(leader_heading_rad, 0.0);
  switch_.reset();
  filter_started_ = false;
}

PathKinematics FollowerReference::step(const LeaderObservation& leader) {
  const State& chi = leader.state;
  const State& chi_dot = leader.state_rate;
  LeaderPose pose;
  pose.motion.pos_m = Eigen::Vector2d(chi[kX], chi[kY]);
  pose.motion.vel_mps = earth_velocity_mps(chi);
  pose.motion.acc_mps2 = earth_acceleration_mps2(chi, chi_dot);
  const double raw_heading = chi[kPsi];
  const TrackingDifferentiator::Output smoothed = differentiator_.step(raw_heading);
  smoothed_weight_ = switch_.step(leader.distance_to_desired_m);
  // psi' = r cos(phi); psi'' = r' cos(phi) - r p sin(phi).
  const double raw_rate = chi[kR] * std::cos(chi[kPhi]);
  const double raw_accel = chi_dot[kR] * std::cos(chi[kPhi]) - chi[kR] * chi[kP] * std::sin(chi[kPhi]);
  const double w = smoothed_weight_;
  if (settings_.rates_from_differentiator) {
    pose.heading_rad = raw_heading + w * wrap_angle_rad(smoothed.heading_rad - raw_heading);
    pose.heading_rate_radps = smoothed.rate_radps;
    pose.heading_accel_radps2 = smoothed.accel_radps2;
  } else if (w >= 1.0) {
    pose.heading_rad = unwrap_near_rad(smoothed.heading_rad, raw_heading);
    pose.heading_rate_radps = smoothed.rate_radps;
    pose.heading_accel_radps2 = smoothed.accel_radps2;
  } else if (w <= 0.0) {
    pose.heading_rad = raw_heading;
    pose.heading_rate_radps = raw_rate;
    pose.heading_accel_radps2 = raw_accel;
  } else {
    // A convex mix along the short arc; the weight's own rate is left out of the derivatives
    // (it moves with the leader's error, slowly against the heading terms).
    pose.heading_rad = raw_heading + w * wrap_angle_rad(smoothed.heading_rad - raw_heading);
    pose.heading_rate_radps = w * smoothed.rate_radps + (1.0 - w) * raw_rate;
    pose.heading_accel_radps2 = w * smoothed.accel_radps2 + (1.0 - w) * raw_accel;
  }
  PathKinematics slot = formation_slot(pose, settings_.offset_body_m);
  const double tc = settings_.acceleration_filter_s;
  if (tc > 0.0) {
    if (!filter_started_) {
      acc_stage1_mps2_ = slot.acc_mps2;
      acc_stage2_mps2_ = slot.acc_mps2;
      filter_started_ = true;
    }
    // Exact discretization of x' = (in - x) / tc over one step, cascaded twice.
    const double gain = 1.0 - std::exp(-settings_.step_s / tc);
    acc_stage1_mps2_ += gain * (slot.acc_mps2 - acc_stage1_mps2_);
    acc_stage2_mps2_ += gain * (acc_stage1_mps2_ - acc_stage2_mps2_);
    slot.acc_mps2 = acc_stage2_mps2_;
    slot.jerk_mps3 = (acc_stage1_mps2_ - acc_stage2_mps2_) / tc;
  }
  return slot;
}

}  // namespace usv
