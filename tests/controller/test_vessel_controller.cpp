// ctl::VesselController: the one wiring of a vessel's controller (observer, controller of the
// chosen horizon, previous input, d_hat policy, finite guard), black-box through its header.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "alloc_counter.hpp"
#include "controller/vessel_controller.hpp"
#include "controller_test_support.hpp"
#include "formation/formation_geometry.hpp"
#include "formation/input_limits.hpp"
#include "model/vessel_model.hpp"

namespace usv::ctl {
namespace {

VesselControllerSettings settings(bool leader, ControllerVariant variant = ControllerVariant::kOurs,
                                  double period_s = 0.1) {
  VesselControllerSettings s;
  s.control = test::line_settings(variant);
  s.control.period_s = period_s;
  s.leader = leader;
  s.offset_body_m = Eigen::Vector2d(-3.0, 6.0);
  return s;
}

State at(double x_m, double y_m) { return test::at_rest(x_m, y_m); }

TEST(HorizonFor, ArticleSevenStepsOursTwoSecondsAtEveryPeriod) {
  EXPECT_EQ(horizon_for(ControllerVariant::kArticle, 0.1).prediction_steps, 7);
  EXPECT_EQ(horizon_for(ControllerVariant::kArticle, 0.05).prediction_steps, 7);
  EXPECT_EQ(horizon_for(ControllerVariant::kOurs, 0.1).prediction_steps, 20);
  EXPECT_EQ(horizon_for(ControllerVariant::kOurs, 0.1).control_moves, 20);
  EXPECT_EQ(horizon_for(ControllerVariant::kOurs, 0.075).prediction_steps, 20);
  EXPECT_EQ(horizon_for(ControllerVariant::kOurs, 0.05).prediction_steps, 40);
  EXPECT_EQ(horizon_for(ControllerVariant::kOurs, 0.05).control_moves, 20);
  for (double h : {0.01, 0.02, 0.05, 0.07, 0.075, 0.1, 0.2}) {
    const Horizon n = horizon_for(ControllerVariant::kOurs, h);
    EXPECT_NEAR(n.prediction_steps * h, h < kFinePeriodS ? 40 * h : 20 * h, 1e-12);
    EXPECT_LE(n.control_moves, n.prediction_steps);
  }
}

TEST(VesselController, BuildsTheControllerOfTheChosenHorizon) {
  for (double h : {0.05, 0.1}) {
    VesselController c(settings(true, ControllerVariant::kOurs, h));
    int steps = 0;
    // The prediction holds x(k) .. x(k + Np + 1) (the terminal step beyond the horizon).
    c.visit_mpc([&steps](const auto& mpc) { steps = static_cast<int>(mpc.predicted_states().size()) - 2; });
    EXPECT_EQ(steps, horizon_for(ControllerVariant::kOurs, h).prediction_steps);
    EXPECT_EQ(c.horizon().prediction_steps, steps);
  }
}

TEST(VesselController, ObserverGainScaleDefaultsToTheVariantsAndScalesBothGains) {
  EXPECT_EQ(default_observer_gain_scale(ControllerVariant::kOurs), kOursObserverGainScale);
  EXPECT_EQ(default_observer_gain_scale(ControllerVariant::kArticle), 1.0);
  const ObserverGains table2;
  const ObserverGains g = observer_gains_scaled(2.5);
  EXPECT_TRUE(g.lambda1.isApprox(2.5 * table2.lambda1));
  EXPECT_TRUE(g.lambda2.isApprox(2.5 * table2.lambda2));
  EXPECT_EQ(g.delta1, table2.delta1);
}

TEST(VesselController, ANonFiniteCommandNeverLeavesAndIsCounted) {
  VesselController c(settings(true));
  State chi = at(3.0, 10.0);
  c.restart(chi);
  chi[kU] = std::numeric_limits<double>::quiet_NaN();
  const VesselStep& r = c.step(0.0, chi, 0.1, nullptr);
  EXPECT_TRUE(r.tau.allFinite());
  if (r.non_finite_replaced) {
    EXPECT_EQ(r.tau, Input::Zero());
    EXPECT_EQ(c.non_finite_commands(), 1u);
  }
  // Whatever the MPC made of it, the guard holds for the next, good, step as well.
  chi[kU] = 0.0;
  EXPECT_TRUE(c.step(0.1, chi, 0.1, nullptr).tau.allFinite());
}

TEST(VesselController, AfterRestartTheFirstCommandStartsFromZeroInput) {
  VesselController c(settings(true));
  State chi = at(3.0, 10.0);
  c.restart(chi);
  const InputLimits limits;
  Input previous = Input::Zero();
  for (int k = 0; k < 30; ++k) {
    const VesselStep& r = c.step(0.1 * k, chi, 0.1, nullptr);
    ASSERT_TRUE(within_input_limits(limits, r.tau, previous));
    previous = r.tau;
  }
  ASSERT_FALSE(within_input_limits(limits, previous, Input::Zero()));  // more than one increment from zero by now
  c.restart(chi);
  // The MPC's increment is bounded by the rate limits: a controller that kept its previous
  // input would start near `previous`, not within one increment of zero.
  EXPECT_TRUE(within_input_limits(limits, c.step(3.0, chi, 0.1, nullptr).tau, Input::Zero()));
}

TEST(VesselController, TheEstimateIsZeroWithoutTheObserverAndTheObserversOtherwise) {
  VesselControllerSettings with = settings(true);
  VesselControllerSettings without = with;
  without.use_observer = false;
  VesselController a(with), b(without);
  State chi = at(3.0, 10.0);
  a.restart(chi);
  b.restart(chi);
  for (int k = 0; k < 5; ++k) {
    chi[kU] += 0.05;  // accelerating faster than the zero input explains: the observer sees a force
    EXPECT_EQ(a.step(0.1 * k, chi, 0.1, nullptr).estimate, a.observer().estimate());
    EXPECT_EQ(b.step(0.1 * k, chi, 0.1, nullptr).estimate, Disturbance::Zero());
  }
  EXPECT_GT(a.observer().estimate().norm(), 0.0);
  EXPECT_GT(b.observer().estimate().norm(), 0.0);  // it still runs
}

TEST(VesselController, AFollowerWithoutABroadcastCommandsZero) {
  VesselController f(settings(false));
  f.restart(at(4.0, 14.0));
  const VesselStep& r = f.step(0.0, at(4.0, 14.0), 0.1, nullptr);
  EXPECT_EQ(r.tau, Input::Zero());
  EXPECT_FALSE(f.is_leader());
}

TEST(VesselController, AFollowerTracksTheLeadersBroadcastWithoutHeapAtEveryHorizon) {
  for (const auto& [variant, h] : {std::pair{ControllerVariant::kOurs, 0.1}, std::pair{ControllerVariant::kOurs, 0.05},
                                   std::pair{ControllerVariant::kArticle, 0.1}}) {
    VesselController leader(settings(true, variant, h));
    VesselController follower(settings(false, variant, h));
    State xl = at(3.0, 10.0), xf = at(4.0, 14.0);
    leader.restart(xl);
    follower.restart(xf);
    Input ul = Input::Zero(), uf = Input::Zero();
    const VesselParams params;
    usv::test::AllocationCounter counter;
    const int steps = static_cast<int>(std::lround(30.0 / h));  // 30 s: case 1 converges in 14
    for (int k = 0; k < steps; ++k) {
      const double t = k * h;
      ul = leader.step(t, xl, h, nullptr).tau;
      uf = follower.step(t, xf, h, &leader.broadcast()).tau;
      xl = rk4_step(params, xl, ul, DisturbanceSource{}, t, h);
      xf = rk4_step(params, xf, uf, DisturbanceSource{}, t, h);
    }
    EXPECT_EQ(counter.allocations(), 0u);
    EXPECT_TRUE(broadcast_valid(leader.broadcast()));
    EXPECT_TRUE(xf.allFinite() && xl.allFinite());
    // Ours brings the follower to its slot, L = (-3, 6) in the leader's body frame; the article's
    // literal variant does not (docs/mpc.md: it loses case 1's followers).
    if (variant == ControllerVariant::kArticle) continue;
    const Eigen::Vector2d slot = Eigen::Vector2d(xl[kX], xl[kY]) + rotation(xl[kPsi]) * Eigen::Vector2d(-3.0, 6.0);
    EXPECT_LT((Eigen::Vector2d(xf[kX], xf[kY]) - slot).norm(), 1.0) << "h = " << h;
  }
}

}  // namespace
}  // namespace usv::ctl
