#pragma once
#include <Eigen/Core>

#include "formation/path_kinematics.hpp"

namespace usv {

enum class PathKind { kLine, kCircle, kSine };

/// The leader's predefined path Y_ld(t), one of three families (paper.md section 6):
///  - line:   Y = origin + velocity * t
///  - circle: x = centre_x + radius sin(omega t + phase), y = centre_y - radius cos(omega t + phase)
///  - sine:   x = origin_x + velocity_x t, y = origin_y + amplitude sin(omega t + phase)
struct LeaderPath {
  PathKind kind = PathKind::kLine;
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();       ///< line, sine: position at t = 0; circle: centre
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();   ///< line: velocity; sine: x of it is the along speed
  double radius_m = 0.0;                                    ///< circle
  double amplitude_m = 0.0;                                 ///< sine
  double omega_radps = 0.0;                                 ///< circle, sine
  double phase_rad = 0.0;                                   ///< circle, sine

  static LeaderPath line(const Eigen::Vector2d& origin_m, const Eigen::Vector2d& velocity_mps);
  static LeaderPath circle(const Eigen::Vector2d& centre_m, double radius_m, double omega_radps, double phase_rad);
  static LeaderPath sine(const Eigen::Vector2d& origin_m, double speed_x_mps, double amplitude_m, double omega_radps,
                         double phase_rad);
};

/// Position and its first three derivatives, analytic, at time t_s.
PathKinematics evaluate_path(const LeaderPath& path, double t_s);

/// The path's largest speed over all t: |velocity| (line), radius |omega| (circle),
/// sqrt(velocity_x^2 + (amplitude omega)^2) (sine).
double path_max_speed_mps(const LeaderPath& path);

}  // namespace usv
