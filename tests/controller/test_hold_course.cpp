// The degraded behaviour (hold course, slow down) and the leader-link age rule.
#include <gtest/gtest.h>

#include <cmath>

#include "common/angles.hpp"
#include "controller/hold_course.hpp"
#include "controller/leader_link.hpp"
#include "formation/input_limits.hpp"
#include "model/vessel_model.hpp"

namespace usv::ctl {
namespace {

TEST(LeaderLink, FreshThenDegradedThenLostAsTheTrajectoryAges) {
  const LeaderLinkSettings s{1.0, 5.0};
  EXPECT_EQ(leader_link_state(false, 0.0, s), LeaderLinkState::kLost);
  EXPECT_EQ(leader_link_state(true, -0.2, s), LeaderLinkState::kFresh);  // a sender clock a little ahead
  EXPECT_EQ(leader_link_state(true, 0.0, s), LeaderLinkState::kFresh);
  EXPECT_EQ(leader_link_state(true, 1.0, s), LeaderLinkState::kFresh);
  EXPECT_EQ(leader_link_state(true, 1.01, s), LeaderLinkState::kDegraded);
  EXPECT_EQ(leader_link_state(true, 5.0, s), LeaderLinkState::kDegraded);
  EXPECT_EQ(leader_link_state(true, 5.01, s), LeaderLinkState::kLost);
  EXPECT_EQ(leader_link_state(true, std::nan(""), s), LeaderLinkState::kLost);
}

TEST(HoldCourse, HoldsTheHeadingItHadAndSlowsToSteerageSpeedWithinTheLimits) {
  const VesselParams params;
  const InputLimits limits;
  HoldCourse hold(params);
  // Under way at 1 m/s, heading 0.7 rad, turning and rolling.
  State chi = State::Zero();
  chi[kPsi] = 0.7;
  chi[kU] = 1.0;
  chi[kR] = 0.2;
  chi[kP] = 0.1;
  hold.start(chi);
  Input tau = Input(30.0, 0.0, 2.0);
  const double h = 0.1;
  for (int k = 0; k < 600; ++k) {
    const Input next = hold.step(chi, tau);
    ASSERT_TRUE(within_input_limits(limits, next, tau)) << k;
    tau = next;
    chi = rk4_step(params, chi, tau, DisturbanceSource{}, k * h, h);
  }
  EXPECT_NEAR(wrap_angle_rad(chi[kPsi] - 0.7), 0.0, 0.01);
  EXPECT_NEAR(chi[kU], HoldCourseSettings{}.speed_mps, 0.02);
  EXPECT_NEAR(chi[kR], 0.0, 1e-3);
  EXPECT_NEAR(chi[kPhi], 0.0, 1e-2);
}

TEST(HoldCourse, HoldsItsHeadingAgainstASteadyYawDisturbance) {
  const VesselParams params;
  HoldCourse hold(params);
  State chi = State::Zero();
  chi[kU] = 0.3;
  hold.start(chi);
  const Disturbance d(0.0, 0.0, 0.0, 0.3);  // N m on yaw
  Input tau = Input::Zero();
  for (int k = 0; k < 600; ++k) {
    tau = hold.step(chi, tau);
    chi = rk4_step(
        params, chi, tau,
        DisturbanceSource{[](const void* c, double) { return *static_cast<const Disturbance*>(c); }, &d}, k * 0.1, 0.1);
  }
  // A proportional law leaves a steady offset of d / k_psi: bounded, and small for the gains.
  EXPECT_LT(std::fabs(wrap_angle_rad(chi[kPsi])), 0.3 / HoldCourseSettings{}.heading_gain_nm_per_rad + 0.01);
}

}  // namespace
}  // namespace usv::ctl
