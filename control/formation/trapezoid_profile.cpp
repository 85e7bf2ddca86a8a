#include "formation/trapezoid_profile.hpp"

#include <cmath>

namespace usv {

void TrapezoidProfile::set(double start_m, double speed, double accel) {
  start_m_ = start_m;
  speed_ = speed;
  accel_ = accel;
  if (!(start_m > 1e-12) || !(speed > 0.0) || !(accel > 0.0)) {
    start_m_ = 0.0;
    accel_time_s_ = duration_s_ = 0.0;
    return;
  }
  if (start_m < speed * speed / accel) speed_ = std::sqrt(start_m * accel);  // triangular
  accel_time_s_ = speed_ / accel_;
  duration_s_ = start_m_ / speed_ + accel_time_s_;
}

void TrapezoidProfile::at(double tau_s, double& d, double& d_rate, double& d_accel) const {
  const double t1 = accel_time_s_;
  const double total = duration_s_;
  if (tau_s >= total) {
    d = d_rate = d_accel = 0.0;
  } else if (tau_s <= 0.0) {
    d = start_m_;
    d_rate = d_accel = 0.0;
  } else if (tau_s < t1) {
    d = start_m_ - 0.5 * accel_ * tau_s * tau_s;
    d_rate = -accel_ * tau_s;
    d_accel = -accel_;
  } else if (tau_s <= total - t1) {
    d = start_m_ - 0.5 * accel_ * t1 * t1 - speed_ * (tau_s - t1);
    d_rate = -speed_;
    d_accel = 0.0;
  } else {
    const double rest = total - tau_s;
    d = 0.5 * accel_ * rest * rest;
    d_rate = -accel_ * rest;
    d_accel = accel_;
  }
}

}  // namespace usv
