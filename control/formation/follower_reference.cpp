#include "formation/follower_reference.hpp"

#include <cmath>

#include "common/angles.hpp"

namespace usv {

FollowerReference::FollowerReference(const FollowerReferenceSettings& settings)
    : settings_(settings), differentiator_(settings.td_speed_factor_radps, settings.step_s) {}

void FollowerReference::reset(double leader_heading_rad) {
  differentiator_.reset(leader_heading_rad, 0.0);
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
  used_smoothed_ = use_smoothed_heading(leader.distance_to_desired_m, settings_.td_trigger_m);
  if (used_smoothed_) {
    pose.heading_rad = unwrap_near_rad(smoothed.heading_rad, raw_heading);
    pose.heading_rate_radps = smoothed.rate_radps;
    pose.heading_accel_radps2 = smoothed.accel_radps2;
  } else {
    // psi' = r cos(phi); psi'' = r' cos(phi) - r p sin(phi).
    pose.heading_rad = raw_heading;
    pose.heading_rate_radps = chi[kR] * std::cos(chi[kPhi]);
    pose.heading_accel_radps2 = chi_dot[kR] * std::cos(chi[kPhi]) - chi[kR] * chi[kP] * std::sin(chi[kPhi]);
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
