// The leader's along-path transition (control/formation/path_time_shift.*): the reference stays on
// the path, starts at the vessel's along-track position, keeps its speed between the fraction
// and nominal plus the closing speed, has the derivatives of its position (central differences)
// and becomes the path at the end.
#include <gtest/gtest.h>

#include <cmath>

#include "formation/path_time_shift.hpp"

namespace usv {
namespace path_time_shift_test {

const LeaderPath kLine = LeaderPath::line(Eigen::Vector2d(0.0, 4.0), Eigen::Vector2d(0.8, 0.32));
const LeaderPath kSine = LeaderPath::sine(Eigen::Vector2d(0.0, 10.0), 0.75, 5.0, 0.075, 0.0);

// Distance of p from the line through kLine.
double off_line_m(const Eigen::Vector2d& p) {
  const Eigen::Vector2d d = kLine.velocity_mps.normalized();
  const Eigen::Vector2d r = p - kLine.origin_m;
  return std::fabs(r.x() * d.y() - r.y() * d.x());
}

void expect_derivatives_of_position(const PathTimeShift& shift, const LeaderPath& path, double t0_s, double t1_s) {
  const double e = 1e-5;
  for (int i = 0; i < 300; ++i) {
    const double t = t0_s + (t1_s - t0_s) * (i + 0.37) / 300.0;  // off the profile's corners
    const PathKinematics k = shift.apply(t, path);
    const PathKinematics kp = shift.apply(t + e, path);
    const PathKinematics km = shift.apply(t - e, path);
    EXPECT_LT(((kp.pos_m - km.pos_m) / (2 * e) - k.vel_mps).norm(), 1e-6) << t;
    EXPECT_LT(((kp.vel_mps - km.vel_mps) / (2 * e) - k.acc_mps2).norm(), 1e-5) << t;
  }
}

TEST(PathTimeShift, AheadStartsAtTheVesselSlowsAndStaysOnThePath) {
  PathTimeShift shift;
  const double speed = kLine.velocity_mps.norm();
  shift.start(2.0, 5.0, speed);
  ASSERT_TRUE(shift.active(2.0));
  const PathKinematics start = shift.apply(2.0, kLine);
  const PathKinematics desired = evaluate_path(kLine, 2.0);
  EXPECT_NEAR((start.pos_m - desired.pos_m).norm(), 5.0, 1e-12);
  EXPECT_GT((start.pos_m - desired.pos_m).dot(desired.vel_mps), 0.0);
  const TransitionSettings s;
  for (int i = 0; i <= 400; ++i) {
    const double t = 2.0 + (shift.duration_s() + 1.0) * i / 400.0;
    const PathKinematics k = shift.apply(t, kLine);
    EXPECT_LT(off_line_m(k.pos_m), 1e-9) << t;
    // Course along the path's: the heading of the reference never swings.
    EXPECT_LT(std::fabs(k.vel_mps.normalized().dot(kLine.velocity_mps.normalized()) - 1.0), 1e-12) << t;
    EXPECT_GE(k.vel_mps.norm(), s.min_along_speed_fraction * speed - 1e-12) << t;
    EXPECT_LE(k.vel_mps.norm(), speed + 1e-12) << t;
    EXPECT_LE(k.acc_mps2.norm(), s.closing_accel_mps2 + 1e-12) << t;
  }
  EXPECT_FALSE(shift.active(2.0 + shift.duration_s() + 1e-9));
  const double end = 2.0 + shift.duration_s() + 0.5;
  EXPECT_LT((shift.apply(end, kLine).pos_m - evaluate_path(kLine, end).pos_m).norm(), 1e-12);
  expect_derivatives_of_position(shift, kLine, 2.0, end);
}

TEST(PathTimeShift, BehindCatchesUpWithinTheClosingSpeed) {
  PathTimeShift shift;
  const double speed = kLine.velocity_mps.norm();
  shift.start(0.0, -6.0, speed);
  const PathKinematics start = shift.apply(0.0, kLine);
  EXPECT_LT((start.pos_m - evaluate_path(kLine, 0.0).pos_m).dot(kLine.velocity_mps), 0.0);
  EXPECT_NEAR((start.pos_m - evaluate_path(kLine, 0.0).pos_m).norm(), 6.0, 1e-12);
  const TransitionSettings s;
  double fastest = 0.0;
  for (int i = 0; i <= 400; ++i) {
    const double t = shift.duration_s() * i / 400.0;
    const PathKinematics k = shift.apply(t, kLine);
    EXPECT_LT(off_line_m(k.pos_m), 1e-9) << t;
    EXPECT_LE(k.vel_mps.norm(), speed + s.closing_speed_mps + 1e-12) << t;
    fastest = std::max(fastest, k.vel_mps.norm());
  }
  EXPECT_NEAR(fastest, speed + s.closing_speed_mps, 1e-9);  // 6 m is long enough to cruise
  expect_derivatives_of_position(shift, kLine, 0.0, shift.duration_s() + 0.5);
}

TEST(PathTimeShift, OnACurvedPathTheDerivativesAreThoseOfThePosition) {
  PathTimeShift shift;
  shift.start(1.0, 2.7, evaluate_path(kSine, 1.0).vel_mps.norm());
  for (int i = 0; i <= 50; ++i) {
    const double t = 1.0 + shift.duration_s() * i / 50.0;
    // On the path: the sine's y at the reference's x.
    const PathKinematics k = shift.apply(t, kSine);
    const double path_time = (k.pos_m.x() - kSine.origin_m.x()) / 0.75;
    EXPECT_NEAR(k.pos_m.y(), evaluate_path(kSine, path_time).pos_m.y(), 1e-9) << t;
  }
  expect_derivatives_of_position(shift, kSine, 1.0, 1.0 + shift.duration_s() + 0.5);
}

TEST(PathTimeShift, NoShiftOnAPathAtRestOrWithoutAGap) {
  PathTimeShift shift;
  shift.start(0.0, 3.0, 0.0);
  EXPECT_FALSE(shift.active(0.0));
  shift.start(0.0, 0.0, 0.8);
  EXPECT_FALSE(shift.active(0.0));
  shift.start(0.0, std::nan(""), 0.8);
  EXPECT_FALSE(shift.active(0.0));
  EXPECT_LT((shift.apply(3.0, kLine).pos_m - evaluate_path(kLine, 3.0).pos_m).norm(), 1e-12);
}

}  // namespace path_time_shift_test
}  // namespace usv
