#include "formation/transition_reference.hpp"

#include <algorithm>
#include <cmath>

namespace usv {

void TransitionReference::start(double t_s, const Eigen::Vector2d& vessel_pos_m, const PathKinematics& desired,
                                const Eigen::Vector2d& nominal_vel_mps) {
  const Eigen::Vector2d offset = vessel_pos_m - desired.pos_m;
  distance0_m_ = offset.norm();
  started_ = true;
  ++activations_;
  t_on_s_ = t_s;
  if (!(distance0_m_ > 1e-9)) {
    profile_ = TrapezoidProfile();
    duration_s_ = 0.0;
    return;
  }
  direction_ = offset / distance0_m_;
  double speed = settings_.closing_speed_mps;
  const double accel = settings_.closing_accel_mps2;
  const double nominal = nominal_vel_mps.norm();
  if (nominal > 1e-6) {
    // Ahead of the slot, closing means slowing down: keep at least a fraction of the nominal speed.
    const double along = direction_.dot(nominal_vel_mps) / nominal;
    if (along > 0.0) {
      speed = std::min(speed, (1.0 - settings_.min_along_speed_fraction) * nominal / along);
    }
  }
  profile_.set(distance0_m_, speed, accel);
  duration_s_ = profile_.duration_s();
}

void TransitionReference::profile(double tau_s, double& d_m, double& d_rate_mps, double& d_accel_mps2) const {
  if (!started_) {
    d_m = d_rate_mps = d_accel_mps2 = 0.0;
    return;
  }
  profile_.at(tau_s, d_m, d_rate_mps, d_accel_mps2);
}

PathKinematics TransitionReference::apply(double t_s, const PathKinematics& desired) const {
  double d = 0.0;
  double d1 = 0.0;
  double d2 = 0.0;
  profile(t_s - t_on_s_, d, d1, d2);
  PathKinematics out = desired;
  out.pos_m += d * direction_;
  out.vel_mps += d1 * direction_;
  out.acc_mps2 += d2 * direction_;
  return out;
}

}  // namespace usv
