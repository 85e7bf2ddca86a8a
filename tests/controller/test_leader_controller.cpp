// The article's variant of the leader controller (Method 1 as published, docs/mpc.md): the
// assumed trajectory it broadcasts (Eq. 5-6) and the TD-smoothed heading (Eq. 7-9). Our variant
// runs in every closed-loop test (tests/sim, tests/firmware).
#include <gtest/gtest.h>

#include <cmath>

#include "common/angles.hpp"
#include "controller/leader_controller.hpp"
#include "controller_test_support.hpp"
#include "formation/tracking_differentiator.hpp"
#include "model/vessel_model.hpp"

namespace usv::ctl {
namespace {

constexpr int kNp = kArticleHorizon;
using Leader = LeaderController<kNp>;

FormationControlSettings article_settings() { return test::line_settings(ControllerVariant::kArticle); }

State on_the_path(const FormationControlSettings& s, double t_s) {
  DesiredStateGenerator gen(s.vessel, desired_settings_of(s));
  return gen.reset(evaluate_path(s.leader_path, t_s), Disturbance::Zero(), 0.4).chi;
}

TEST(LeaderControllerArticle, SettingsAreTheArticlesLiteralChoices) {
  const FormationControlSettings article = article_settings();
  EXPECT_EQ(mpc_settings_of(article).linearization, mpc::Linearization::kDesired);
  EXPECT_FALSE(mpc_settings_of(article).terminal_reuse.enabled);
  EXPECT_EQ(desired_settings_of(article).max_drift_rad, DesiredStateSettings{}.max_drift_rad);
  FormationControlSettings ours = article;
  ours.variant = ControllerVariant::kOurs;
  EXPECT_EQ(mpc_settings_of(ours).linearization, mpc::Linearization::kCurrentState);
  EXPECT_TRUE(mpc_settings_of(ours).terminal_reuse.enabled);
  EXPECT_EQ(desired_settings_of(ours).max_drift_rad, kOursMaxDriftRad);
  // The article's Q for every vessel; ours for the leader, and heavier on a follower's x, y, u, v.
  const Eigen::Matrix<double, kStateDim, 1> q = article.q_diagonal;
  EXPECT_EQ(mpc_settings_of(article, mpc::VesselRole::kFollower).q_diagonal, q);
  EXPECT_EQ(mpc_settings_of(ours, mpc::VesselRole::kLeader).q_diagonal, q);
  const Eigen::Matrix<double, kStateDim, 1> follower = mpc_settings_of(ours, mpc::VesselRole::kFollower).q_diagonal;
  for (int i = 0; i < kStateDim; ++i) {
    const double scale = (i == kX || i == kY)   ? kOursFollowerPositionWeightScale
                         : (i == kU || i == kV) ? kOursFollowerVelocityWeightScale
                                                : 1.0;
    EXPECT_EQ(follower[i], scale * q[i]) << i;
  }
}

TEST(LeaderControllerArticle, FirstBroadcastIntegratesTheDesiredInputsThenShiftsThePrediction) {
  const FormationControlSettings s = article_settings();
  ASSERT_EQ(Leader::kStride, 1);
  Leader leader(s);
  State chi = on_the_path(s, 0.0);
  chi[kY] += 1.0;  // 1 m off the path, beyond td_trigger_m
  leader.reset(chi);
  const Input tau0 = Input(10.0, 0.0, 0.0);
  leader.step(0.0, chi, tau0, Disturbance::Zero());
  const LeaderBroadcast& b1 = leader.broadcast();
  ASSERT_EQ(b1.count, kNp + 1);
  EXPECT_EQ(b1.time_s, 0.0);
  EXPECT_TRUE(broadcast_valid(b1));
  // Step 1: no earlier prediction, so the assumed states are an Euler rollout from the measured
  // state under the desired inputs (Eq. 5 with u = tau_d).
  State x = chi;
  for (int s_ = 0; s_ <= kNp; ++s_) {
    EXPECT_NEAR(b1.points[s_].x_m, x[kX], 1e-12) << s_;
    EXPECT_NEAR(b1.points[s_].y_m, x[kY], 1e-12) << s_;
    x = x + s.period_s * vessel_dynamics(s.vessel, x, leader.reference().tau[s_], Disturbance::Zero());
  }
  // Far from the path, the heading that rotates the offsets is the tracking differentiator's
  // output along the assumed headings (Eq. 7-9), not the raw heading.
  {
    TrackingDifferentiator td(s.td_speed_factor_radps, s.period_s);
    td.reset(chi[kPsi], 0.0);
    State xs = chi;
    for (int s_ = 0; s_ <= kNp; ++s_) {
      const TrackingDifferentiator::Output smooth = td.step(xs[kPsi]);
      EXPECT_NEAR(b1.points[s_].heading_rad, unwrap_near_rad(smooth.heading_rad, xs[kPsi]), 1e-12) << s_;
      EXPECT_NEAR(b1.points[s_].heading_rate_radps, smooth.rate_radps, 1e-12) << s_;
      xs = xs + s.period_s * vessel_dynamics(s.vessel, xs, leader.reference().tau[s_], Disturbance::Zero());
    }
  }

  // Step 2: the assumed trajectory is the previous step's prediction moved one period on.
  const std::array<State, kNp + 2> predicted = leader.mpc().predicted_states();
  State chi2 = predicted[1];
  leader.step(s.period_s, chi2, leader.mpc().predicted_inputs()[0], Disturbance::Zero());
  const LeaderBroadcast& b2 = leader.broadcast();
  EXPECT_EQ(b2.time_s, s.period_s);
  for (int s_ = 0; s_ <= kNp; ++s_) {
    EXPECT_EQ(b2.points[s_].x_m, predicted[s_ + 1][kX]) << s_;
    EXPECT_EQ(b2.points[s_].y_m, predicted[s_ + 1][kY]) << s_;
  }
  EXPECT_TRUE(broadcasts_consistent(b1, b2, s.period_s, s.period_s));
}

TEST(LeaderControllerArticle, OnThePathTheRawHeadingIsBroadcast) {
  const FormationControlSettings s = article_settings();
  Leader leader(s);
  const State chi = on_the_path(s, 0.0);
  leader.reset(chi);
  // Start from the desired input so the first rollout stays on the path (within td_trigger_m).
  DesiredStateGenerator gen(s.vessel, desired_settings_of(s));
  const Input tau_d = gen.reset(evaluate_path(s.leader_path, 0.0), Disturbance::Zero(), 0.4).tau;
  leader.step(0.0, chi, tau_d, Disturbance::Zero());
  const LeaderBroadcast& b = leader.broadcast();
  State x = chi;
  for (int s_ = 0; s_ <= kNp; ++s_) {
    const Eigen::Vector2d off = Eigen::Vector2d(x[kX], x[kY]) - evaluate_path(s.leader_path, s_ * s.period_s).pos_m;
    ASSERT_LE(off.norm(), s.td_trigger_m) << s_;
    EXPECT_NEAR(b.points[s_].heading_rad, x[kPsi], 1e-12) << s_;
    EXPECT_NEAR(b.points[s_].heading_rate_radps, x[kR] * std::cos(x[kPhi]), 1e-12) << s_;
    x = x + s.period_s * vessel_dynamics(s.vessel, x, leader.reference().tau[s_], Disturbance::Zero());
  }
}

}  // namespace
}  // namespace usv::ctl
