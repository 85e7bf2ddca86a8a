#include <gtest/gtest.h>

#include <algorithm>

#include "formation/leader_path.hpp"

namespace usv {
namespace {

void expect_derivatives_consistent(const LeaderPath& path) {
  const double h = 1e-4;
  for (double t : {0.0, 3.7, 21.0, 77.3}) {
    const PathKinematics k = evaluate_path(path, t);
    const PathKinematics kp = evaluate_path(path, t + h);
    const PathKinematics km = evaluate_path(path, t - h);
    EXPECT_LT(((kp.pos_m - km.pos_m) / (2 * h) - k.vel_mps).norm(), 1e-7) << t;
    EXPECT_LT(((kp.vel_mps - km.vel_mps) / (2 * h) - k.acc_mps2).norm(), 1e-7) << t;
    EXPECT_LT(((kp.acc_mps2 - km.acc_mps2) / (2 * h) - k.jerk_mps3).norm(), 1e-7) << t;
  }
}

TEST(LeaderPath, LineOfCase1) {
  const LeaderPath path = LeaderPath::line(Eigen::Vector2d(0.0, 4.0), Eigen::Vector2d(0.8, 0.32));
  const PathKinematics k = evaluate_path(path, 10.0);
  EXPECT_DOUBLE_EQ(k.pos_m.x(), 8.0);
  EXPECT_DOUBLE_EQ(k.pos_m.y(), 0.4 * 8.0 + 4.0);
  expect_derivatives_consistent(path);
}

TEST(LeaderPath, CircleOfCase2) {
  const LeaderPath path = LeaderPath::circle(Eigen::Vector2d(25.0, 25.0), 25.0, 0.04, 0.0);
  for (double t : {0.0, 12.0, 80.0}) {
    const PathKinematics k = evaluate_path(path, t);
    EXPECT_NEAR(k.pos_m.x(), 25.0 * (std::sin(0.04 * t) + 1.0), 1e-12);
    EXPECT_NEAR(k.pos_m.y(), 25.0 * (1.0 - std::cos(0.04 * t)), 1e-12);
    EXPECT_NEAR(k.vel_mps.norm(), 1.0, 1e-12);
  }
  expect_derivatives_consistent(path);
}

TEST(LeaderPath, SineOfCase3) {
  const LeaderPath path = LeaderPath::sine(Eigen::Vector2d(0.0, 10.0), 0.75, 5.0, 0.075, 0.0);
  const PathKinematics k = evaluate_path(path, 20.0);
  EXPECT_NEAR(k.pos_m.x(), 15.0, 1e-12);
  EXPECT_NEAR(k.pos_m.y(), 10.0 + 5.0 * std::sin(1.5), 1e-12);
  expect_derivatives_consistent(path);
}

// The bound on a file's path speed (docs/scenarios.md, input bounds) is this largest speed: it is
// reached, and never exceeded, along each path.
TEST(LeaderPath, MaxSpeedIsTheLargestSpeedAlongThePath) {
  const LeaderPath paths[] = {LeaderPath::line(Eigen::Vector2d(0.0, 4.0), Eigen::Vector2d(0.8, 0.32)),
                              LeaderPath::circle(Eigen::Vector2d(25.0, 25.0), 25.0, -0.04, 0.3),
                              LeaderPath::sine(Eigen::Vector2d(0.0, 10.0), 0.75, 5.0, 0.075, 0.0)};
  for (const LeaderPath& path : paths) {
    double largest = 0.0;
    for (double t = 0.0; t < 200.0; t += 0.01) largest = std::max(largest, evaluate_path(path, t).vel_mps.norm());
    EXPECT_LE(largest, path_max_speed_mps(path) + 1e-12);
    EXPECT_NEAR(largest, path_max_speed_mps(path), 1e-6);
  }
}

}  // namespace
}  // namespace usv
