// HeadingSwitch (control/formation/heading_switch.hpp): the Eq. 9 switch between the smoothed and
// the raw leader heading, with its hysteresis and blend variants, on constructed distance signals.
#include <gtest/gtest.h>

#include <cmath>

#include "common/angles.hpp"
#include "formation/follower_reference.hpp"
#include "formation/heading_switch.hpp"
#include "formation/tracking_differentiator.hpp"

namespace usv {
namespace heading_switch_test {

/// A leader hovering about the band: 0.1 m + 0.05 m sin(2 pi t / 3 s) plus a 0.02 m ripple at
/// 1.3 Hz, sampled at 0.1 s (it crosses 0.1 m many times).
double hovering_distance_m(int k) {
  const double t = 0.1 * k;
  return 0.1 + 0.05 * std::sin(2.0 * kPi * t / 3.0) + 0.02 * std::sin(2.0 * kPi * 1.3 * t);
}

int count_changes(HeadingSwitch& sw, int steps) {
  int changes = 0;
  double last = sw.step(hovering_distance_m(0));
  for (int k = 1; k < steps; ++k) {
    const double w = sw.step(hovering_distance_m(k));
    if (w != last) ++changes;
    last = w;
  }
  return changes;
}

TEST(HeadingSwitch, WithoutHysteresisOrBlendItIsTheArticlesRuleAtEveryStep) {
  HeadingSwitch sw(HeadingSwitchSettings{0.1, 0.0, 0.0});
  for (int k = 0; k < 600; ++k) {
    const double d = hovering_distance_m(k);
    const double w = sw.step(d);
    ASSERT_EQ(w, use_smoothed_heading(d, 0.1) ? 1.0 : 0.0) << "k = " << k << ", d = " << d;
  }
  // The signal does cross the band often, so the rule above chatters (the problem hysteresis solves).
  HeadingSwitch again(HeadingSwitchSettings{0.1, 0.0, 0.0});
  EXPECT_GT(count_changes(again, 600), 20);
}

TEST(HeadingSwitch, HysteresisDoesNotChatterAcrossTheBand) {
  // The hovering leader stays below 0.1 + 0.08 m: once it has entered beta the raw heading is held.
  HeadingSwitch sw(HeadingSwitchSettings{0.1, 0.08, 0.0});
  EXPECT_EQ(sw.step(2.0), 1.0);  // far: smoothed
  int changes = 0;
  double last = 1.0;
  for (int k = 0; k < 600; ++k) {
    const double w = sw.step(hovering_distance_m(k));
    if (w != last) ++changes;
    last = w;
  }
  EXPECT_EQ(changes, 1);  // one switch to raw, none back
  EXPECT_EQ(last, 0.0);
  EXPECT_TRUE(sw.raw_held());
  // Leaving the wider band releases it; re-entering beta (not just the wider band) holds it again.
  EXPECT_EQ(sw.step(0.18), 0.0);
  EXPECT_EQ(sw.step(0.1801), 1.0);
  EXPECT_EQ(sw.step(0.15), 1.0);
  EXPECT_EQ(sw.step(0.1), 0.0);
  sw.reset();
  EXPECT_FALSE(sw.raw_held());
  EXPECT_EQ(sw.step(0.15), 1.0);
}

TEST(HeadingSwitch, BlendIsContinuousInTheDistance) {
  HeadingSwitch sw(HeadingSwitchSettings{0.1, 0.0, 0.5});
  EXPECT_EQ(sw.step(0.0), 0.0);
  EXPECT_EQ(sw.step(0.1), 0.0);
  EXPECT_NEAR(sw.step(0.35), 0.5, 1e-12);
  EXPECT_EQ(sw.step(0.6), 1.0);
  EXPECT_EQ(sw.step(3.0), 1.0);
  // Sweep the distance down and up in 1 mm steps: the weight never moves by more than 1 mm / 0.5 m.
  double last = sw.step(1.0);
  for (int k = 1; k <= 2000; ++k) {
    const double d = k <= 1000 ? 1.0 - 0.001 * k : 0.001 * (k - 1000);
    const double w = sw.step(d);
    ASSERT_GE(w, 0.0);
    ASSERT_LE(w, 1.0);
    ASSERT_LE(std::abs(w - last), 0.001 / 0.5 + 1e-12) << "d = " << d;
    last = w;
  }
}

TEST(FollowerReference, BlendMixesTheSmoothedAndRawHeadingsByTheWeight) {
  FollowerReferenceSettings settings;
  settings.offset_body_m = Eigen::Vector2d(0.0, 5.0);
  settings.td_trigger_m = 0.1;
  settings.td_blend_m = 1.0;
  FollowerReference ref(settings);
  ref.reset(0.0);
  LeaderObservation leader;
  leader.state[kPsi] = 0.4;             // the differentiator still says 0
  leader.distance_to_desired_m = 0.35;  // weight 0.25 of the smoothed heading
  const PathKinematics slot = ref.step(leader);
  EXPECT_NEAR(ref.smoothed_heading_weight(), 0.25, 1e-12);
  const double psi = 0.75 * 0.4;
  EXPECT_NEAR(slot.pos_m.x(), -5.0 * std::sin(psi), 1e-12);
  EXPECT_NEAR(slot.pos_m.y(), 5.0 * std::cos(psi), 1e-12);
}

TEST(FollowerReference, HysteresisHoldsTheRawHeadingWhileTheLeaderHovers) {
  FollowerReferenceSettings settings;
  settings.offset_body_m = Eigen::Vector2d(0.0, 5.0);
  settings.td_hysteresis_m = 0.3;
  FollowerReference held(settings);
  settings.td_hysteresis_m = 0.0;
  FollowerReference article(settings);
  held.reset(0.0);
  article.reset(0.0);
  LeaderObservation leader;
  leader.state[kPsi] = 0.5;
  for (double d : {0.05, 0.2, 0.3, 0.15}) {
    leader.distance_to_desired_m = d;
    const PathKinematics a = article.step(leader);
    const PathKinematics h = held.step(leader);
    EXPECT_FALSE(held.used_smoothed_heading()) << d;
    EXPECT_NEAR(h.pos_m.x(), -5.0 * std::sin(0.5), 1e-12) << d;
    EXPECT_EQ(article.used_smoothed_heading(), d > 0.1) << d;
    if (d > 0.1) {
      EXPECT_GT(std::abs(a.pos_m.x() - h.pos_m.x()), 0.1) << d;
    }
  }
}


TEST(FollowerReference, RatesFromTheDifferentiatorKeepTheLeadersYawChatterOutOfTheSlot) {
  // The raw heading places the slot (leader within beta); the leader yaws at 0.5 rad/s with a
  // yaw acceleration of 3 rad/s^2 (one input increment), the differentiator still at rest.
  FollowerReferenceSettings settings;
  settings.offset_body_m = Eigen::Vector2d(0.0, 5.0);
  LeaderObservation leader;
  leader.state[kPsi] = 0.2;
  leader.state[kR] = 0.5;
  leader.state_rate[kR] = 3.0;
  leader.distance_to_desired_m = 0.05;
  FollowerReference measured(settings);
  settings.rates_from_differentiator = true;
  FollowerReference smoothed(settings);
  measured.reset(0.2);
  smoothed.reset(0.2);
  const PathKinematics a = measured.step(leader);
  const PathKinematics b = smoothed.step(leader);
  EXPECT_FALSE(smoothed.used_smoothed_heading());
  EXPECT_NEAR((a.pos_m - b.pos_m).norm(), 0.0, 1e-12);  // same place: the raw heading
  // Measured rates: the slot moves at r |L| = 2.5 m/s about the leader; the differentiator's: not at all.
  EXPECT_NEAR(a.vel_mps.norm(), 2.5, 1e-9);
  EXPECT_NEAR(b.vel_mps.norm(), 0.0, 1e-12);
  EXPECT_GT(a.acc_mps2.norm(), 10.0);
  EXPECT_NEAR(b.acc_mps2.norm(), 0.0, 1e-12);
}

}  // namespace heading_switch_test
}  // namespace usv
