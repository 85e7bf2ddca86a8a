#include "controller/leader_broadcast.hpp"

#include <array>
#include <cmath>

#include "common/angles.hpp"

namespace usv::ctl {

namespace {

/// Value, first and second derivative at tau of the quintic with the given end values,
/// derivatives and second derivatives over [0, span].
struct Quintic {
  std::array<double, 6> c{};
  Quintic(double p0, double v0, double a0, double p1, double v1, double a1, double span) {
    const double t = span;
    const double t2 = t * t;
    const double t3 = t2 * t;
    const double dp = p1 - p0;
    c[0] = p0;
    c[1] = v0;
    c[2] = 0.5 * a0;
    c[3] = (20.0 * dp - (8.0 * v1 + 12.0 * v0) * t - (3.0 * a0 - a1) * t2) / (2.0 * t3);
    c[4] = (-30.0 * dp + (14.0 * v1 + 16.0 * v0) * t + (3.0 * a0 - 2.0 * a1) * t2) / (2.0 * t3 * t);
    c[5] = (12.0 * dp - 6.0 * (v1 + v0) * t + (a1 - a0) * t2) / (2.0 * t3 * t2);
  }
  void eval(double tau, double& p, double& v, double& a) const {
    p = c[0] + tau * (c[1] + tau * (c[2] + tau * (c[3] + tau * (c[4] + tau * c[5]))));
    v = c[1] + tau * (2.0 * c[2] + tau * (3.0 * c[3] + tau * (4.0 * c[4] + tau * 5.0 * c[5])));
    a = 2.0 * c[2] + tau * (6.0 * c[3] + tau * (12.0 * c[4] + tau * 20.0 * c[5]));
  }
};

void extrapolate(double p0, double v0, double a0, double tau, double& p, double& v, double& a) {
  p = p0 + tau * v0 + 0.5 * tau * tau * a0;
  v = v0 + tau * a0;
  a = a0;
}

bool finite(const BroadcastPoint& p) {
  return std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.vx_mps) && std::isfinite(p.vy_mps) &&
         std::isfinite(p.ax_mps2) && std::isfinite(p.ay_mps2) && std::isfinite(p.heading_rad) &&
         std::isfinite(p.heading_rate_radps) && std::isfinite(p.heading_accel_radps2);
}

}  // namespace

BroadcastPoint point_of(const LeaderPose& pose) {
  BroadcastPoint p;
  p.x_m = pose.motion.pos_m.x();
  p.y_m = pose.motion.pos_m.y();
  p.vx_mps = pose.motion.vel_mps.x();
  p.vy_mps = pose.motion.vel_mps.y();
  p.ax_mps2 = pose.motion.acc_mps2.x();
  p.ay_mps2 = pose.motion.acc_mps2.y();
  p.heading_rad = pose.heading_rad;
  p.heading_rate_radps = pose.heading_rate_radps;
  p.heading_accel_radps2 = pose.heading_accel_radps2;
  return p;
}

bool broadcast_valid(const LeaderBroadcast& b) {
  if (b.count < 2 || b.count > kBroadcastMaxPoints || b.stride_steps < 1 || !std::isfinite(b.time_s)) return false;
  for (int i = 0; i < b.count; ++i) {
    if (!finite(b.points[i])) return false;
  }
  return true;
}

bool broadcasts_consistent(const LeaderBroadcast& earlier, const LeaderBroadcast& later, double period_s,
                           double elapsed_s, const BroadcastContinuity& tolerance) {
  if (!(std::fabs(later.time_s - (earlier.time_s + elapsed_s)) <= tolerance.time_tolerance_s)) return false;
  const double horizon_s = (earlier.count - 1) * earlier.stride_steps * period_s;
  if (!(later.time_s - earlier.time_s <= horizon_s)) return true;  // beyond what earlier predicted
  const LeaderPose predicted = pose_at(earlier, period_s, later.time_s);
  const double dx = later.points[0].x_m - predicted.motion.pos_m.x();
  const double dy = later.points[0].y_m - predicted.motion.pos_m.y();
  return std::hypot(dx, dy) <= tolerance.position_tolerance_m;
}

LeaderPose pose_at(const LeaderBroadcast& b, double period_s, double t_s) {
  const double span_s = b.stride_steps * period_s;
  const double rel_s = t_s - b.time_s;
  // Segment index: clamp to the first or last point outside the covered interval.
  int seg = static_cast<int>(std::floor(rel_s / span_s + 1e-9));
  std::array<double, 3> x{};  // value, first and second derivative
  std::array<double, 3> y{};
  std::array<double, 3> hd{};
  if (seg < 0 || seg >= b.count - 1) {
    const int i = seg < 0 ? 0 : b.count - 1;
    const BroadcastPoint& p = b.points[i];
    const double tau = rel_s - i * span_s;
    extrapolate(p.x_m, p.vx_mps, p.ax_mps2, tau, x[0], x[1], x[2]);
    extrapolate(p.y_m, p.vy_mps, p.ay_mps2, tau, y[0], y[1], y[2]);
    extrapolate(p.heading_rad, p.heading_rate_radps, p.heading_accel_radps2, tau, hd[0], hd[1], hd[2]);
  } else {
    const BroadcastPoint& p0 = b.points[seg];
    const BroadcastPoint& p1 = b.points[seg + 1];
    const double tau = rel_s - seg * span_s;
    Quintic(p0.x_m, p0.vx_mps, p0.ax_mps2, p1.x_m, p1.vx_mps, p1.ax_mps2, span_s).eval(tau, x[0], x[1], x[2]);
    Quintic(p0.y_m, p0.vy_mps, p0.ay_mps2, p1.y_m, p1.vy_mps, p1.ay_mps2, span_s).eval(tau, y[0], y[1], y[2]);
    const double h1 = unwrap_near_rad(p1.heading_rad, p0.heading_rad);
    Quintic(p0.heading_rad, p0.heading_rate_radps, p0.heading_accel_radps2, h1, p1.heading_rate_radps,
            p1.heading_accel_radps2, span_s)
        .eval(tau, hd[0], hd[1], hd[2]);
  }
  LeaderPose pose;
  pose.motion.pos_m = Eigen::Vector2d(x[0], y[0]);
  pose.motion.vel_mps = Eigen::Vector2d(x[1], y[1]);
  pose.motion.acc_mps2 = Eigen::Vector2d(x[2], y[2]);
  pose.heading_rad = hd[0];
  pose.heading_rate_radps = hd[1];
  pose.heading_accel_radps2 = hd[2];
  return pose;
}

}  // namespace usv::ctl
