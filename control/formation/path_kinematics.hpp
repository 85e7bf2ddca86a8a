#pragma once
#include <Eigen/Core>

namespace usv {

/// A point moving in the local earth frame (x north, y east) with its time derivatives.
struct PathKinematics {
  Eigen::Vector2d pos_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d vel_mps = Eigen::Vector2d::Zero();
  Eigen::Vector2d acc_mps2 = Eigen::Vector2d::Zero();
  Eigen::Vector2d jerk_mps3 = Eigen::Vector2d::Zero();
};

}  // namespace usv
