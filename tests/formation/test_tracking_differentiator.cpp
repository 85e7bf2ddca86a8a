#include <gtest/gtest.h>

#include <cmath>

#include "common/angles.hpp"
#include "formation/follower_reference.hpp"
#include "formation/tracking_differentiator.hpp"

namespace usv {
namespace {

TEST(TrackingDifferentiator, FollowsItsDiscreteEquations) {
  const double alpha = 1.3;
  const double h = 0.1;
  TrackingDifferentiator td(alpha, h);
  td.reset(0.2, -0.1);
  double psi = 0.2;
  double r = -0.1;
  for (int s = 0; s < 200; ++s) {
    const double input = 0.8 * std::sin(0.05 * s) + 0.3;
    const TrackingDifferentiator::Output out = td.step(input);
    EXPECT_NEAR(out.heading_rad, psi, 1e-12);
    EXPECT_NEAR(out.rate_radps, r, 1e-12);
    const double accel = -alpha * alpha * (psi - input) - 2.0 * alpha * r;
    EXPECT_NEAR(out.accel_radps2, accel, 1e-12);
    psi += h * r;
    r += h * accel;
  }
}

TEST(TrackingDifferentiator, ConvergesToAConstantHeadingWithoutOvershoot) {
  TrackingDifferentiator td(1.0, 0.1);
  td.reset(0.0, 0.0);
  double last = 0.0;
  for (int s = 0; s < 300; ++s) {
    last = td.step(1.0).heading_rad;
    EXPECT_LE(last, 1.0 + 1e-9);  // critically damped
  }
  EXPECT_NEAR(last, 1.0, 1e-3);
}

TEST(TrackingDifferentiator, WrapsTheHeadingDifference) {
  // From just below +pi to just above -pi the short way is +0.2 rad, not -2 pi + 0.2.
  TrackingDifferentiator td(1.0, 0.1);
  td.reset(kPi - 0.1, 0.0);
  const TrackingDifferentiator::Output out = td.step(-kPi + 0.1);
  EXPECT_NEAR(out.accel_radps2, 0.2, 1e-9);
}

TEST(TrackingDifferentiator, SwitchingRuleUsesTheSmoothedHeadingOnlyOutsideBeta) {
  EXPECT_TRUE(use_smoothed_heading(0.5, 0.1));
  EXPECT_TRUE(use_smoothed_heading(0.1000001, 0.1));
  EXPECT_FALSE(use_smoothed_heading(0.1, 0.1));
  EXPECT_FALSE(use_smoothed_heading(0.02, 0.1));
}

TEST(FollowerReference, SwitchesBetweenSmoothedAndRawLeaderHeading) {
  FollowerReferenceSettings settings;
  settings.offset_body_m = Eigen::Vector2d(0.0, 5.0);
  settings.td_speed_factor_radps = 1.0;
  settings.td_trigger_m = 0.1;
  FollowerReference ref(settings);
  ref.reset(0.0);
  LeaderObservation leader;
  leader.state[kPsi] = 1.0;  // the leader has turned; the differentiator still says 0
  leader.distance_to_desired_m = 2.0;
  const PathKinematics far = ref.step(leader);
  EXPECT_TRUE(ref.used_smoothed_heading());
  EXPECT_NEAR(far.pos_m.x(), 0.0, 1e-12);  // rotated with heading 0: starboard offset along +y
  EXPECT_NEAR(far.pos_m.y(), 5.0, 1e-12);
  leader.distance_to_desired_m = 0.05;
  const PathKinematics near = ref.step(leader);
  EXPECT_FALSE(ref.used_smoothed_heading());
  EXPECT_NEAR(near.pos_m.x(), -5.0 * std::sin(1.0), 1e-12);
  EXPECT_NEAR(near.pos_m.y(), 5.0 * std::cos(1.0), 1e-12);
}

}  // namespace
}  // namespace usv
