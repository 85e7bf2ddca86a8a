#include "pid/pid_tracker.hpp"

#include <algorithm>
#include <cmath>

#include "common/angles.hpp"

namespace usv {

PidTracker::PidTracker(const VesselParams& params, const PidGains& gains, const InputLimits& limits,
                       double period_s)
    : params_(params), gains_(gains), limits_(limits), period_s_(period_s) {}

void PidTracker::reset() {
  surge_integral_m_ = 0.0;
  los_integral_m_ = 0.0;
  heading_integral_rads_ = 0.0;
  roll_integral_rads_ = 0.0;
}

Input PidTracker::step(const State& chi, const Input& tau_prev, const DesiredState& desired) {
  const PidGains& g = gains_;
  const VesselParams& q = params_;
  const double h = period_s_;

  // Position error in the desired path frame.
  const double ex = desired.chi[kX] - chi[kX];
  const double ey = desired.chi[kY] - chi[kY];
  const double cc = std::cos(desired.course_rad);
  const double sc = std::sin(desired.course_rad);
  const double along_m = ex * cc + ey * sc;
  const double cross_m = -ex * sc + ey * cc;

  // Surge: speed reference from the along-track error, then a speed PI on top of the feed-forward.
  const double u_d = desired.chi[kU];
  const double u_ref = std::clamp(u_d + g.along_track_gain_ps * along_m, 0.0, g.max_speed_ref_mps);
  const double speed_error = u_ref - chi[kU];
  const auto resistance = [&q](double u) { return (q.x_u_kgps + q.x_uu_kgpm * std::abs(u)) * u; };
  const double tau_u = desired.tau[kTauU] + resistance(u_ref) - resistance(u_d) +
                       q.m11() * (g.surge_kp_ps * speed_error + g.surge_ki_ps2 * surge_integral_m_);

  // Yaw: integral line-of-sight (Borhaug et al. 2008) around the desired heading.
  const double los_cross = cross_m + g.los_integral_gain * los_integral_m_;
  const double psi_ref = desired.chi[kPsi] + std::atan2(los_cross, g.lookahead_m);
  const double heading_error = wrap_angle_rad(psi_ref - chi[kPsi]);
  const double tau_r = desired.tau[kTauR] + q.m44() * (g.heading_kp_ps2 * heading_error +
                                                       g.heading_kd_ps * (desired.chi[kR] - chi[kR]) +
                                                       g.heading_ki_ps3 * heading_integral_rads_);

  // Roll: regulate to zero.
  const double tau_p = desired.tau[kTauP] - (g.roll_kp_nmprad * chi[kPhi] + g.roll_kd_nmsprad * chi[kP] +
                                             g.roll_ki_nmprads * roll_integral_rads_);

  const Input command(tau_u, tau_p, tau_r);
  Input tau = apply_input_limits(limits_, command, tau_prev);
  // Conditional integration: an integrator is frozen only while its channel is clipped and its
  // error would drive the command further into the clip (tau - command > 0: clipped from below).
  // Freezing on any clip locks an integral that itself holds the command at a bound: a follower
  // then sat at tau_u = 0 for seconds while falling behind its slot.
  const Input clipped = tau - command;
  const auto may_integrate = [](double clip, double error) {
    constexpr double kSaturated = 1e-9;
    return !((clip > kSaturated && error < 0.0) || (clip < -kSaturated && error > 0.0));
  };
  if (may_integrate(clipped[kTauU], speed_error)) {
    surge_integral_m_ += h * speed_error;
  }
  const double los_rate = g.lookahead_m * cross_m / (g.lookahead_m * g.lookahead_m + los_cross * los_cross);
  los_integral_m_ = std::clamp(los_integral_m_ + h * los_rate, -g.los_integral_limit_m, g.los_integral_limit_m);
  if (may_integrate(clipped[kTauR], heading_error)) {
    heading_integral_rads_ += h * heading_error;
  }
  // The roll integral enters with a minus sign: a positive roll lowers tau_p.
  if (may_integrate(clipped[kTauP], -chi[kPhi])) {
    roll_integral_rads_ += h * chi[kPhi];
  }
  return tau;
}

}  // namespace usv
