// The feasible transition reference (control/formation/transition_reference.*): the offset
// profile D(t) against its closed form (trapezoidal or triangular), its derivatives against
// finite differences, the ahead-of-slot speed cap, and the degenerate starts.
#include <gtest/gtest.h>

#include <cmath>

#include "formation/transition_reference.hpp"

namespace usv {
namespace {

PathKinematics at_origin() {
  PathKinematics k;
  k.vel_mps = Eigen::Vector2d(0.3, -0.1);
  k.acc_mps2 = Eigen::Vector2d(0.01, 0.02);
  return k;
}

// D' and D'' against central differences of D and D' at interior points of each phase, D
// non-increasing from D(0) = d0 to 0, |D'| <= speed, |D''| <= accel.
void expect_consistent_profile(const TransitionReference& tr, double d0, double speed, double accel) {
  const double total = tr.duration_s();
  double d = 0, d1 = 0, d2 = 0;
  tr.profile(0.0, d, d1, d2);
  EXPECT_DOUBLE_EQ(d, d0);
  EXPECT_EQ(d1, 0.0);
  double previous = d0;
  const double e = 1e-6;
  for (int i = 1; i < 400; ++i) {
    const double t = total * i / 400.0;
    tr.profile(t, d, d1, d2);
    EXPECT_LE(d, previous + 1e-12) << t;
    previous = d;
    EXPECT_LE(std::fabs(d1), speed * (1 + 1e-12)) << t;
    EXPECT_LE(std::fabs(d2), accel * (1 + 1e-12)) << t;
    double dp = 0, dm = 0, d1p = 0, d1m = 0, unused = 0;
    tr.profile(t + e, dp, d1p, unused);
    tr.profile(t - e, dm, d1m, unused);
    EXPECT_NEAR((dp - dm) / (2 * e), d1, 1e-6) << t;
    // D'' jumps where the phases meet: compare only where both neighbours are in one phase.
    double d2p = 0, d2m = 0;
    tr.profile(t + e, unused, unused, d2p);
    tr.profile(t - e, unused, unused, d2m);
    if (d2p == d2m) {
      EXPECT_NEAR((d1p - d1m) / (2 * e), d2, 1e-6) << t;
    }
  }
  tr.profile(total, d, d1, d2);
  EXPECT_EQ(d, 0.0);
  EXPECT_EQ(d1, 0.0);
  tr.profile(total * (1 - 1e-9), d, d1, d2);
  EXPECT_NEAR(d, 0.0, 1e-12);
}

TEST(TransitionReference, FarStartGivesATrapezoidalProfileOfTheClosingSpeed) {
  const TransitionSettings settings;  // 0.8 m/s, 0.2 m/s^2
  TransitionReference tr(settings);
  const PathKinematics desired = at_origin();
  // 10 m to the east; no nominal velocity, so no ahead-of-slot cap.
  tr.start(5.0, Eigen::Vector2d(0.0, 10.0), desired, Eigen::Vector2d::Zero());
  EXPECT_EQ(tr.activations(), 1);
  // Accelerate 4 s (1.6 m), cruise 6.8 m at 0.8 m/s (8.5 s), brake 4 s: 16.5 s.
  EXPECT_NEAR(tr.duration_s(), 10.0 / 0.8 + 0.8 / 0.2, 1e-12);
  expect_consistent_profile(tr, 10.0, 0.8, 0.2);
  double d = 0, d1 = 0, d2 = 0;
  tr.profile(2.0, d, d1, d2);  // accelerating: D = d0 - a t^2 / 2
  EXPECT_NEAR(d, 10.0 - 0.5 * 0.2 * 4.0, 1e-12);
  EXPECT_NEAR(d1, -0.4, 1e-12);
  EXPECT_NEAR(d2, -0.2, 1e-12);
  tr.profile(10.0, d, d1, d2);  // cruising
  EXPECT_NEAR(d, 10.0 - 1.6 - 0.8 * 6.0, 1e-12);
  EXPECT_NEAR(d1, -0.8, 1e-12);
  EXPECT_EQ(d2, 0.0);
  // The reference starts at the vessel and is the true one shifted along the start direction.
  EXPECT_TRUE(tr.active(5.0));
  const PathKinematics at_start = tr.apply(5.0, desired);
  EXPECT_NEAR((at_start.pos_m - Eigen::Vector2d(0.0, 10.0)).norm(), 0.0, 1e-12);
  const PathKinematics later = tr.apply(15.0, desired);
  tr.profile(10.0, d, d1, d2);
  EXPECT_NEAR((later.pos_m - desired.pos_m - d * Eigen::Vector2d(0.0, 1.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((later.vel_mps - desired.vel_mps - d1 * Eigen::Vector2d(0.0, 1.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((later.acc_mps2 - desired.acc_mps2).norm(), 0.0, 1e-12);
  // Finished: the true reference itself, and no longer active.
  EXPECT_FALSE(tr.active(5.0 + 16.5));
  const PathKinematics done = tr.apply(30.0, desired);
  EXPECT_EQ(done.pos_m, desired.pos_m);
  EXPECT_EQ(done.vel_mps, desired.vel_mps);
}

TEST(TransitionReference, ShortStartGivesATriangularProfile) {
  TransitionReference tr;
  // 1 m < 0.8^2 / 0.2 = 3.2 m: peak speed sqrt(d0 a), duration 2 sqrt(d0 / a).
  tr.start(0.0, Eigen::Vector2d(0.6, 0.8), PathKinematics{}, Eigen::Vector2d::Zero());
  EXPECT_NEAR(tr.duration_s(), 2.0 * std::sqrt(1.0 / 0.2), 1e-12);
  expect_consistent_profile(tr, 1.0, std::sqrt(0.2), 0.2);
  double d = 0, d1 = 0, d2 = 0;
  tr.profile(0.5 * tr.duration_s(), d, d1, d2);
  EXPECT_NEAR(d, 0.5, 1e-12);
  EXPECT_NEAR(d1, -std::sqrt(0.2), 1e-12);
}

TEST(TransitionReference, AheadOfTheSlotKeepsAShareOfTheNominalSpeed) {
  TransitionReference tr;
  const Eigen::Vector2d nominal(1.0, 0.0);
  // 10 m ahead (along the nominal velocity): closing at most (1 - 0.4) x 1 m/s = 0.6 m/s.
  tr.start(0.0, Eigen::Vector2d(10.0, 0.0), PathKinematics{}, nominal);
  EXPECT_NEAR(tr.duration_s(), 10.0 / 0.6 + 0.6 / 0.2, 1e-12);
  expect_consistent_profile(tr, 10.0, 0.6, 0.2);
  // 10 m behind: closing speeds the vessel up, the full 0.8 m/s applies.
  TransitionReference behind;
  behind.start(0.0, Eigen::Vector2d(-10.0, 0.0), PathKinematics{}, nominal);
  EXPECT_NEAR(behind.duration_s(), 10.0 / 0.8 + 0.8 / 0.2, 1e-12);
}

TEST(TransitionReference, DegenerateStartsAndTimesOutsideTheProfile) {
  TransitionReference idle;
  EXPECT_FALSE(idle.active(0.0));
  const PathKinematics desired = at_origin();
  const PathKinematics untouched = idle.apply(1.0, desired);  // never started: the true reference
  EXPECT_EQ(untouched.pos_m, desired.pos_m);
  EXPECT_EQ(untouched.vel_mps, desired.vel_mps);

  // Starting at the desired point: nothing to close, zero duration, never active.
  TransitionReference zero;
  zero.start(3.0, desired.pos_m, desired, Eigen::Vector2d(1.0, 0.0));
  EXPECT_EQ(zero.duration_s(), 0.0);
  EXPECT_EQ(zero.activations(), 1);
  EXPECT_FALSE(zero.active(3.0));
  const PathKinematics same = zero.apply(3.0, desired);
  EXPECT_EQ(same.pos_m, desired.pos_m);
  EXPECT_EQ(same.acc_mps2, desired.acc_mps2);

  // A clock that went back before the switch-on is outside the profile.
  TransitionReference tr;
  tr.start(10.0, Eigen::Vector2d(5.0, 0.0), PathKinematics{}, Eigen::Vector2d::Zero());
  EXPECT_TRUE(tr.active(10.0));
  EXPECT_FALSE(tr.active(9.9));
}

}  // namespace
}  // namespace usv
