#include "formation/leader_path.hpp"

#include <cmath>

namespace usv {

LeaderPath LeaderPath::line(const Eigen::Vector2d& origin_m, const Eigen::Vector2d& velocity_mps) {
  LeaderPath path;
  path.kind = PathKind::kLine;
  path.origin_m = origin_m;
  path.velocity_mps = velocity_mps;
  return path;
}

LeaderPath LeaderPath::circle(const Eigen::Vector2d& centre_m, double radius_m, double omega_radps,
                              double phase_rad) {
  LeaderPath path;
  path.kind = PathKind::kCircle;
  path.origin_m = centre_m;
  path.radius_m = radius_m;
  path.omega_radps = omega_radps;
  path.phase_rad = phase_rad;
  return path;
}

LeaderPath LeaderPath::sine(const Eigen::Vector2d& origin_m, double speed_x_mps, double amplitude_m,
                            double omega_radps, double phase_rad) {
  LeaderPath path;
  path.kind = PathKind::kSine;
  path.origin_m = origin_m;
  path.velocity_mps = Eigen::Vector2d(speed_x_mps, 0.0);
  path.amplitude_m = amplitude_m;
  path.omega_radps = omega_radps;
  path.phase_rad = phase_rad;
  return path;
}

PathKinematics evaluate_path(const LeaderPath& path, double t_s) {
  PathKinematics k;
  const double w = path.omega_radps;
  const double angle = w * t_s + path.phase_rad;
  const double s = std::sin(angle);
  const double c = std::cos(angle);
  switch (path.kind) {
    case PathKind::kLine:
      k.pos_m = path.origin_m + path.velocity_mps * t_s;
      k.vel_mps = path.velocity_mps;
      break;
    case PathKind::kCircle: {
      const double rad = path.radius_m;
      k.pos_m = path.origin_m + Eigen::Vector2d(rad * s, -rad * c);
      k.vel_mps = Eigen::Vector2d(rad * w * c, rad * w * s);
      k.acc_mps2 = Eigen::Vector2d(-rad * w * w * s, rad * w * w * c);
      k.jerk_mps3 = Eigen::Vector2d(-rad * w * w * w * c, -rad * w * w * w * s);
      break;
    }
    case PathKind::kSine: {
      const double amp = path.amplitude_m;
      k.pos_m = path.origin_m + Eigen::Vector2d(path.velocity_mps.x() * t_s, amp * s);
      k.vel_mps = Eigen::Vector2d(path.velocity_mps.x(), amp * w * c);
      k.acc_mps2 = Eigen::Vector2d(0.0, -amp * w * w * s);
      k.jerk_mps3 = Eigen::Vector2d(0.0, -amp * w * w * w * c);
      break;
    }
  }
  return k;
}

double path_max_speed_mps(const LeaderPath& path) {
  switch (path.kind) {
    case PathKind::kLine:
      return path.velocity_mps.norm();
    case PathKind::kCircle:
      return std::abs(path.radius_m * path.omega_radps);
    case PathKind::kSine:
      return std::hypot(path.velocity_mps.x(), path.amplitude_m * path.omega_radps);
  }
  return 0.0;
}

}  // namespace usv
