#include <gtest/gtest.h>

#include <cmath>

#include "formation/formation_geometry.hpp"
#include "model/vessel_model.hpp"

namespace usv {
namespace {

// A leader that accelerates along a curve while its heading turns as a cubic in time.
LeaderPose turning_leader(double t) {
  LeaderPose pose;
  pose.motion.pos_m = Eigen::Vector2d(2.0 * t + 0.1 * t * t, std::sin(t) + 0.02 * t * t * t);
  pose.motion.vel_mps = Eigen::Vector2d(2.0 + 0.2 * t, std::cos(t) + 0.06 * t * t);
  pose.motion.acc_mps2 = Eigen::Vector2d(0.2, -std::sin(t) + 0.12 * t);
  pose.motion.jerk_mps3 = Eigen::Vector2d(0.0, -std::cos(t) + 0.12);
  pose.heading_rad = 0.3 + 0.2 * t - 0.05 * t * t + 0.01 * t * t * t;
  pose.heading_rate_radps = 0.2 - 0.1 * t + 0.03 * t * t;
  pose.heading_accel_radps2 = -0.1 + 0.06 * t;
  pose.heading_jerk_radps3 = 0.06;
  return pose;
}

TEST(FormationGeometry, SlotIsTheRotatedOffset) {
  LeaderPose pose;
  pose.motion.pos_m = Eigen::Vector2d(10.0, 20.0);
  pose.heading_rad = std::acos(0.0);
  const PathKinematics slot = formation_slot(pose, Eigen::Vector2d(-3.0, 6.0));
  // Heading 90 deg (east): astern is west (-y), starboard is south (-x).
  EXPECT_NEAR(slot.pos_m.x(), 10.0 - 6.0, 1e-12);
  EXPECT_NEAR(slot.pos_m.y(), 20.0 - 3.0, 1e-12);
}

TEST(FormationGeometry, SlotDerivativesForATurningLeaderMatchFiniteDifferences) {
  const Eigen::Vector2d offset(-5.0, 5.0);
  const double h = 1e-4;
  for (double t : {0.5, 2.0, 4.5}) {
    const PathKinematics k = formation_slot(turning_leader(t), offset);
    const PathKinematics kp = formation_slot(turning_leader(t + h), offset);
    const PathKinematics km = formation_slot(turning_leader(t - h), offset);
    EXPECT_LT(((kp.pos_m - km.pos_m) / (2 * h) - k.vel_mps).norm(), 1e-6) << t;
    EXPECT_LT(((kp.vel_mps - km.vel_mps) / (2 * h) - k.acc_mps2).norm(), 1e-6) << t;
    EXPECT_LT(((kp.acc_mps2 - km.acc_mps2) / (2 * h) - k.jerk_mps3).norm(), 1e-6) << t;
  }
}

TEST(FormationGeometry, EarthAccelerationMatchesTheDerivativeOfTheVelocity) {
  const VesselParams params;
  State chi;
  chi << 1.0, 2.0, 0.1, 0.7, 1.2, 0.15, 0.3, 0.2;
  const Input tau(25.0, 1.0, -2.0);
  const State chi_dot = vessel_dynamics(params, chi, tau, Disturbance::Zero());
  const double h = 1e-6;
  const State plus = chi + h * chi_dot;
  const State minus = chi - h * chi_dot;
  const Eigen::Vector2d numeric = (earth_velocity_mps(plus) - earth_velocity_mps(minus)) / (2 * h);
  EXPECT_LT((earth_acceleration_mps2(chi, chi_dot) - numeric).norm(), 1e-7);
}

}  // namespace
}  // namespace usv
