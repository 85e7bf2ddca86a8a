#pragma once
/// What the controller tests share: Table 2's Q on a straight path, and a vessel at rest.
#include <Eigen/Core>

#include "controller/controller_settings.hpp"

namespace usv::ctl::test {

/// Table 2's Q, the leader's path the line from start_m at velocity_mps.
inline FormationControlSettings line_settings(ControllerVariant variant,
                                              const Eigen::Vector2d& start_m = Eigen::Vector2d(0.0, 4.0),
                                              const Eigen::Vector2d& velocity_mps = Eigen::Vector2d(0.8, 0.32)) {
  FormationControlSettings s;
  s.variant = variant;
  s.q_diagonal << 1000, 1000, 1000, 1000, 100, 100, 100, 100;
  s.leader_path = LeaderPath::line(start_m, velocity_mps);
  return s;
}

/// A vessel at rest at (x_m, y_m), heading north.
inline State at_rest(double x_m, double y_m) {
  State chi = State::Zero();
  chi[kX] = x_m;
  chi[kY] = y_m;
  return chi;
}

}  // namespace usv::ctl::test
