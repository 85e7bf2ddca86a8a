#include "formation/path_time_shift.hpp"

#include <cmath>

namespace usv {

void PathTimeShift::start(double t_s, double along_m, double path_speed_mps) {
  t_on_s_ = t_s;
  profile_ = TrapezoidProfile();
  if (!(path_speed_mps > 1e-6) || !std::isfinite(along_m)) return;
  sign_ = along_m > 0.0 ? 1.0 : -1.0;
  // Ahead: the reference's speed is (1 + T') times the path's, T' < 0, and stays above the
  // fraction; behind: T' > 0, at most closing speed over path speed.
  const double rate = along_m > 0.0 ? 1.0 - settings_.min_along_speed_fraction
                                    : settings_.closing_speed_mps / path_speed_mps;
  profile_.set(std::abs(along_m) / path_speed_mps, rate, settings_.closing_accel_mps2 / path_speed_mps);
}

void PathTimeShift::shift(double t_s, double& shift_s, double& rate, double& accel_ps) const {
  if (!active(t_s)) {
    shift_s = rate = accel_ps = 0.0;
    return;
  }
  profile_.at(t_s - t_on_s_, shift_s, rate, accel_ps);
  shift_s *= sign_;
  rate *= sign_;
  accel_ps *= sign_;
}

PathKinematics PathTimeShift::apply(double t_s, const LeaderPath& path) const {
  double shift_s = 0.0;
  double rate = 0.0;
  double accel = 0.0;
  shift(t_s, shift_s, rate, accel);
  const PathKinematics p = evaluate_path(path, t_s + shift_s);
  const double k = 1.0 + rate;
  PathKinematics out;
  out.pos_m = p.pos_m;
  out.vel_mps = k * p.vel_mps;
  out.acc_mps2 = k * k * p.acc_mps2 + accel * p.vel_mps;
  out.jerk_mps3 = k * k * k * p.jerk_mps3 + 3.0 * k * accel * p.acc_mps2;
  return out;
}

}  // namespace usv
