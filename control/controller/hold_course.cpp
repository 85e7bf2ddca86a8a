#include "controller/hold_course.hpp"

#include <cmath>

#include "common/angles.hpp"

namespace usv::ctl {

HoldCourse::HoldCourse(const VesselParams& params, const HoldCourseSettings& settings, const InputLimits& limits)
    : params_(params), settings_(settings), limits_(limits) {}

void HoldCourse::start(const State& chi) { heading_rad_ = chi[kPsi]; }

Input HoldCourse::step(const State& chi, const Input& tau_prev) const {
  const double u = chi[kU];
  const double target = settings_.speed_mps;
  // Surge: the drag of the target speed as feed-forward, a proportional term for the rest.
  const double drag_n = params_.x_u_kgps * target + params_.x_uu_kgpm * target * std::fabs(target);
  const double tau_u = drag_n + settings_.surge_gain_n_per_mps * (target - u);
  const double heading_error = wrap_angle_rad(heading_rad_ - chi[kPsi]);
  const double tau_r = settings_.heading_gain_nm_per_rad * heading_error - settings_.yaw_damping_nm_per_radps * chi[kR];
  const double tau_p = -settings_.roll_damping_nm_per_radps * chi[kP];
  return apply_input_limits(limits_, Input(tau_u, tau_p, tau_r), tau_prev);
}

}  // namespace usv::ctl
