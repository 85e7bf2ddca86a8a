#include "formation/formation_geometry.hpp"

#include <cmath>

namespace usv {

Eigen::Matrix2d rotation(double psi_rad) {
  const double c = std::cos(psi_rad);
  const double s = std::sin(psi_rad);
  Eigen::Matrix2d rot;
  rot << c, -s, s, c;
  return rot;
}

PathKinematics formation_slot(const LeaderPose& leader, const Eigen::Vector2d& offset_body_m) {
  // d/dt R(psi) = psi' R(psi) S with S the 90-degree rotation; S^2 = -I, S^3 = -S.
  const Eigen::Matrix2d rot = rotation(leader.heading_rad);
  const Eigen::Vector2d rl = rot * offset_body_m;
  const Eigen::Vector2d rsl(-rl.y(), rl.x());
  const double w = leader.heading_rate_radps;
  const double w1 = leader.heading_accel_radps2;
  const double w2 = leader.heading_jerk_radps3;
  PathKinematics slot;
  slot.pos_m = leader.motion.pos_m + rl;
  slot.vel_mps = leader.motion.vel_mps + w * rsl;
  slot.acc_mps2 = leader.motion.acc_mps2 + w1 * rsl - w * w * rl;
  slot.jerk_mps3 = leader.motion.jerk_mps3 + (w2 - w * w * w) * rsl - 3.0 * w * w1 * rl;
  return slot;
}

Eigen::Vector2d earth_acceleration_mps2(const State& chi, const State& chi_dot) {
  const double cps = std::cos(chi[kPsi]);
  const double sps = std::sin(chi[kPsi]);
  const double cph = std::cos(chi[kPhi]);
  const double sph = std::sin(chi[kPhi]);
  const double u = chi[kU];
  const double v = chi[kV];
  const double du = chi_dot[kU];
  const double dv = chi_dot[kV];
  const double dpsi = chi_dot[kPsi];
  const double dphi = chi_dot[kPhi];
  const double ax = du * cps - u * sps * dpsi - dv * sps * cph - v * cps * cph * dpsi + v * sps * sph * dphi;
  const double ay = du * sps + u * cps * dpsi + dv * cps * cph - v * sps * cph * dpsi - v * cps * sph * dphi;
  return Eigen::Vector2d(ax, ay);
}

}  // namespace usv
