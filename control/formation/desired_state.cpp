#include "formation/desired_state.hpp"

#include <algorithm>
#include <cmath>

#include "common/angles.hpp"

namespace usv {

namespace {

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

double sway_residual(const VesselParams& q, double speed_mps, double yaw_rate_radps, double d_v_n, double v) {
  const double u = std::sqrt(std::max(speed_mps * speed_mps - v * v, 0.0));
  return -q.m11() * u * yaw_rate_radps - (q.y_v_kgps + q.y_vv_kgpm * std::abs(v)) * v + d_v_n;
}

}  // namespace

double steady_sway_mps(const VesselParams& q, double speed_mps, double yaw_rate_radps, double d_v_n,
                       double max_drift_rad) {
  if (!(speed_mps > 0.0)) {
    return 0.0;
  }
  double lo = -speed_mps * std::sin(max_drift_rad);
  double hi = -lo;
  double g_lo = sway_residual(q, speed_mps, yaw_rate_radps, d_v_n, lo);
  const double g_hi = sway_residual(q, speed_mps, yaw_rate_radps, d_v_n, hi);
  if (g_lo * g_hi > 0.0) {
    return std::abs(g_lo) < std::abs(g_hi) ? lo : hi;
  }
  constexpr int kMaxBisections = 80;  // interval shrinks by 2^-80: far below double resolution
  for (int i = 0; i < kMaxBisections && hi - lo > 1e-15; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double g_mid = sway_residual(q, speed_mps, yaw_rate_radps, d_v_n, mid);
    if ((g_mid > 0.0) == (g_lo > 0.0)) {
      lo = mid;
      g_lo = g_mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

DesiredState desired_state_at(const VesselParams& q, const PathKinematics& path, double sway_mps,
                              const Disturbance& d_hat, double heading_hint_rad, const DesiredStateSettings& settings) {
  DesiredState out;
  out.chi[kX] = path.pos_m.x();
  out.chi[kY] = path.pos_m.y();
  const Eigen::Vector2d& vel = path.vel_mps;
  const Eigen::Vector2d& acc = path.acc_mps2;
  const Eigen::Vector2d& jerk = path.jerk_mps3;
  const double speed = vel.norm();
  if (speed < settings.min_speed_mps) {
    out.standstill = true;
    out.chi[kPsi] = heading_hint_rad;
    out.course_rad = heading_hint_rad;
    out.tau = Input(-d_hat[kDu], -d_hat[kDp], -d_hat[kDr]);
    return out;
  }
  const double v_limit = speed * std::sin(settings.max_drift_rad);
  const double v = std::clamp(sway_mps, -v_limit, v_limit);
  out.drift_clipped = std::abs(sway_mps) > v_limit;
  const double u = std::sqrt(std::max(speed * speed - v * v, 0.0));

  // Speed and course with their derivatives (U1 = U', U2 = U'', c1 = c', c2 = c'').
  const double u1_speed = vel.dot(acc) / speed;
  const double u2_speed = (acc.squaredNorm() + vel.dot(jerk)) / speed - u1_speed * u1_speed / speed;
  const double course = std::atan2(vel.y(), vel.x());
  const double c1 = cross2(vel, acc) / (speed * speed);
  const double c2 = cross2(vel, jerk) / (speed * speed) - 2.0 * c1 * u1_speed / speed;

  // Sway along the path: m22 v' = -m11 u r - D(v) v + d_v with r = psi_d' = c' - beta', and
  // beta' = v'/u - v U'/(u U); solving for v' leaves the mass (m22 - m11) > 0 in front of it.
  const double m11 = q.m11();
  const double m22 = q.m22();
  const double m44 = q.m44();
  const double k_sway = m22 - m11;
  const double damping = q.y_v_kgps + q.y_vv_kgpm * std::abs(v);
  const double damping_slope = q.y_v_kgps + 2.0 * q.y_vv_kgpm * std::abs(v);
  const double v1 = (-m11 * u * c1 - m11 * v * u1_speed / speed - damping * v + d_hat[kDv]) / k_sway;
  const double du = (speed * u1_speed - v * v1) / u;
  const double v2 = (-m11 * (du * c1 + u * c2) -
                     m11 * (v1 * u1_speed / speed + v * u2_speed / speed - v * u1_speed * u1_speed / (speed * speed)) -
                     damping_slope * v1) /
                    k_sway;
  const double g = v * u1_speed / (u * speed);
  const double dg = (v1 * u1_speed + v * u2_speed) / (u * speed) -
                    v * u1_speed * (du * speed + u * u1_speed) / ((u * speed) * (u * speed));
  const double r = c1 - v1 / u + g;
  const double dr = c2 - (v2 * u - v1 * du) / (u * u) + dg;

  const double drift = std::atan2(v, u);
  out.chi[kPsi] = unwrap_near_rad(course - drift, heading_hint_rad);
  out.chi[kU] = u;
  out.chi[kV] = v;
  out.chi[kR] = r;
  out.course_rad = course;
  out.course_rate_radps = c1;
  out.sway_rate_mps2 = out.drift_clipped ? 0.0 : v1;
  out.yaw_accel_radps2 = dr;
  // Inverse dynamics of the actuated DOF; roll equilibrium at phi_d = 0.
  out.tau[kTauU] = m11 * du - m22 * v * r + (q.x_u_kgps + q.x_uu_kgpm * std::abs(u)) * u - d_hat[kDu];
  out.tau[kTauP] = -d_hat[kDp];
  out.tau[kTauR] = m44 * dr - (m11 - m22) * u * v + (q.n_r_kgm2ps + q.n_rr_kgm2 * std::abs(r)) * r - d_hat[kDr];
  return out;
}

DesiredStateGenerator::DesiredStateGenerator(const VesselParams& params, const DesiredStateSettings& settings)
    : params_(params), settings_(settings) {}

double DesiredStateGenerator::clip_sway(double sway_mps, const PathKinematics& path) const {
  const double v_limit = path.vel_mps.norm() * std::sin(settings_.max_drift_rad);
  return std::clamp(sway_mps, -v_limit, v_limit);
}

const DesiredState& DesiredStateGenerator::reset(const PathKinematics& path, const Disturbance& d_hat,
                                                 double heading_hint_rad) {
  const double speed = path.vel_mps.norm();
  const double c1 = speed > settings_.min_speed_mps ? cross2(path.vel_mps, path.acc_mps2) / (speed * speed) : 0.0;
  sway_mps_ = steady_sway_mps(params_, speed, c1, d_hat[kDv], settings_.max_drift_rad);
  current_ = desired_state_at(params_, path, sway_mps_, d_hat, heading_hint_rad, settings_);
  return current_;
}

const DesiredState& DesiredStateGenerator::advance(const PathKinematics& path, const Disturbance& d_hat, double dt_s) {
  const double heading_hint = current_.chi[kPsi];
  // Heun: slope at the previous sample, predictor, slope at the next sample.
  const double slope_start = current_.sway_rate_mps2;
  const double predicted = clip_sway(sway_mps_ + dt_s * slope_start, path);
  const DesiredState at_end = desired_state_at(params_, path, predicted, d_hat, heading_hint, settings_);
  sway_mps_ = clip_sway(sway_mps_ + 0.5 * dt_s * (slope_start + at_end.sway_rate_mps2), path);
  current_ = desired_state_at(params_, path, sway_mps_, d_hat, heading_hint, settings_);
  return current_;
}

}  // namespace usv
