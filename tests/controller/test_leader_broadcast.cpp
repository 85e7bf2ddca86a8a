#include <gtest/gtest.h>

#include <cmath>

#include "common/angles.hpp"
#include "controller/leader_broadcast.hpp"

namespace usv::ctl {
namespace {

// A quintic in time is reproduced exactly by the quintic Hermite interpolation (closed-form truth).
struct Poly5 {
  double c[6];
  double p(double t) const { return c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5])))); }
  double v(double t) const { return c[1] + t * (2 * c[2] + t * (3 * c[3] + t * (4 * c[4] + t * 5 * c[5]))); }
  double a(double t) const { return 2 * c[2] + t * (6 * c[3] + t * (12 * c[4] + t * 20 * c[5])); }
};

BroadcastPoint sample(const Poly5& x, const Poly5& y, const Poly5& hd, double t) {
  BroadcastPoint p;
  p.x_m = x.p(t);
  p.y_m = y.p(t);
  p.vx_mps = x.v(t);
  p.vy_mps = y.v(t);
  p.ax_mps2 = x.a(t);
  p.ay_mps2 = y.a(t);
  p.heading_rad = wrap_angle_rad(hd.p(t));
  p.heading_rate_radps = hd.v(t);
  p.heading_accel_radps2 = hd.a(t);
  return p;
}

TEST(LeaderBroadcast, InterpolationReproducesQuinticTrajectoriesAndTheirDerivatives) {
  const Poly5 x{{1.0, 2.0, -0.3, 0.05, -0.01, 0.002}};
  const Poly5 y{{-4.0, 0.5, 0.2, -0.04, 0.003, -0.0004}};
  const Poly5 hd{{3.0, 0.8, 0.1, -0.02, 0.004, -0.0003}};  // crosses +pi: exercises unwrapping
  const double h = 0.1, t0 = 12.3;
  LeaderBroadcast b;
  b.time_s = t0;
  b.stride_steps = 2;
  b.count = kBroadcastMaxPoints;
  for (int i = 0; i < b.count; ++i) b.points[i] = sample(x, y, hd, i * b.stride_steps * h);
  ASSERT_TRUE(broadcast_valid(b));
  for (int k = 0; k <= 200; ++k) {
    const double tau = k * 0.01;  // 0 .. 2 s, the covered interval
    const LeaderPose pose = pose_at(b, h, t0 + tau);
    EXPECT_NEAR(pose.motion.pos_m.x(), x.p(tau), 1e-9) << tau;
    EXPECT_NEAR(pose.motion.pos_m.y(), y.p(tau), 1e-9) << tau;
    EXPECT_NEAR(pose.motion.vel_mps.x(), x.v(tau), 1e-8) << tau;
    EXPECT_NEAR(pose.motion.acc_mps2.y(), y.a(tau), 1e-7) << tau;
    EXPECT_NEAR(wrap_angle_rad(pose.heading_rad - hd.p(tau)), 0.0, 1e-9) << tau;
    EXPECT_NEAR(pose.heading_rate_radps, hd.v(tau), 1e-8) << tau;
    EXPECT_NEAR(pose.heading_accel_radps2, hd.a(tau), 1e-7) << tau;
  }
}

TEST(LeaderBroadcast, OutsideTheCoveredIntervalExtrapolatesWithConstantAcceleration) {
  LeaderBroadcast b;
  b.time_s = 5.0;
  b.stride_steps = 1;
  b.count = 2;
  b.points[1] = BroadcastPoint{2.0, 1.0, 1.0, 0.0, 0.5, 0.0, 0.0, 0.1, 0.0};
  b.points[0] = BroadcastPoint{0.9, 1.0, 0.95, 0.0, 0.5, 0.0, -0.01, 0.1, 0.0};
  const LeaderPose after = pose_at(b, 0.1, 5.3);  // 0.2 s beyond point 1
  EXPECT_NEAR(after.motion.pos_m.x(), 2.0 + 0.2 * 1.0 + 0.5 * 0.04 * 0.5, 1e-12);
  EXPECT_NEAR(after.motion.vel_mps.x(), 1.0 + 0.2 * 0.5, 1e-12);
  EXPECT_NEAR(after.heading_rad, 0.02, 1e-12);
  const LeaderPose before = pose_at(b, 0.1, 4.9);  // a follower ahead of the broadcast
  EXPECT_NEAR(before.motion.pos_m.x(), 0.9 - 0.1 * 0.95 + 0.5 * 0.01 * 0.5, 1e-12);
}

TEST(LeaderBroadcast, ValidityRejectsBadCountsStridesAndNonFiniteValues) {
  LeaderBroadcast b;
  b.count = 3;
  EXPECT_TRUE(broadcast_valid(b));
  b.count = 1;
  EXPECT_FALSE(broadcast_valid(b));
  b.count = kBroadcastMaxPoints + 1;
  EXPECT_FALSE(broadcast_valid(b));
  b.count = 3;
  b.stride_steps = 0;
  EXPECT_FALSE(broadcast_valid(b));
  b.stride_steps = 1;
  b.points[2].heading_rate_radps = std::nan("");
  EXPECT_FALSE(broadcast_valid(b));
  EXPECT_EQ(broadcast_stride(20), 2);
  EXPECT_EQ(broadcast_stride(7), 1);
  EXPECT_EQ(broadcast_stride(10), 1);
}

// Broadcasts of a leader moving along x at 1.5 m/s, every 0.1 s, 11 points 0.2 s apart.
LeaderBroadcast straight_run(double t0) {
  const Poly5 x{{0.0, 1.5, 0.0, 0.0, 0.0, 0.0}};
  const Poly5 y{{2.0, 0.0, 0.0, 0.0, 0.0, 0.0}};
  const Poly5 hd{{0.0, 0.0, 0.0, 0.0, 0.0, 0.0}};
  LeaderBroadcast b;
  b.time_s = t0;
  b.stride_steps = 2;
  b.count = kBroadcastMaxPoints;
  for (int i = 0; i < b.count; ++i) b.points[static_cast<std::size_t>(i)] = sample(x, y, hd, t0 + 0.2 * i);
  return b;
}

TEST(LeaderBroadcast, ContinuityAcceptsTheNextBroadcastAndRejectsJumps) {
  const double h = 0.1;
  const LeaderBroadcast first = straight_run(40.0);
  EXPECT_TRUE(broadcasts_consistent(first, straight_run(40.1), h, 0.1));
  EXPECT_TRUE(broadcasts_consistent(first, straight_run(40.1), h, 0.13));  // receive jitter
  // A corrupted time: 40.1 read as 72.868 (bit 15 of the milliseconds flipped), or back in time.
  EXPECT_FALSE(broadcasts_consistent(first, straight_run(72.868), h, 0.1));
  EXPECT_FALSE(broadcasts_consistent(first, straight_run(7.332), h, 0.1));
  // A corrupted position: point 0 moved by 8 m.
  LeaderBroadcast moved = straight_run(40.1);
  moved.points[0].x_m += 8.0;
  EXPECT_FALSE(broadcasts_consistent(first, moved, h, 0.1));
  moved.points[0].x_m -= 6.0;  // 2 m: within the tolerance
  EXPECT_TRUE(broadcasts_consistent(first, moved, h, 0.1));
  // After an outage longer than the horizon (2 s) only the time is checked.
  LeaderBroadcast after_outage = straight_run(45.0);
  after_outage.points[0].y_m += 8.0;
  EXPECT_TRUE(broadcasts_consistent(first, after_outage, h, 5.0));
  EXPECT_FALSE(broadcasts_consistent(first, after_outage, h, 3.0));
}

}  // namespace
}  // namespace usv::ctl
