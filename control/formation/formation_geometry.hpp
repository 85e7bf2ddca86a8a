#pragma once
#include <Eigen/Core>

#include "formation/path_kinematics.hpp"
#include "model/vessel_model.hpp"

namespace usv {

/// The leader's motion as a follower sees it: position and derivatives, and the heading
/// that rotates the formation offset (raw, smoothed, or desired) with its derivatives.
struct LeaderPose {
  PathKinematics motion;
  double heading_rad = 0.0;
  double heading_rate_radps = 0.0;
  double heading_accel_radps2 = 0.0;
  double heading_jerk_radps3 = 0.0;
};

/// Rotation R(psi) from body to earth frame (paper.md Eq. 2).
Eigen::Matrix2d rotation(double psi_rad);

/// Y_jd = Y_l + R(psi_l) L_j and its first three time derivatives (Eq. 2-3).
/// offset_body_m = L_j = [l_x, l_y] in the leader's body frame (x forward, y starboard).
PathKinematics formation_slot(const LeaderPose& leader, const Eigen::Vector2d& offset_body_m);

/// Earth-frame acceleration [x'', y''] of a vessel in state chi moving with chi_dot = f(chi, tau, d).
Eigen::Vector2d earth_acceleration_mps2(const State& chi, const State& chi_dot);

}  // namespace usv
