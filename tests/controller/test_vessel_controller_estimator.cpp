// ctl::VesselController with its onboard estimator (settings.estimator): the leader of case 1
// steered by the estimate of exact-valued measurements of the plant's truth, the observer held
// while the estimator dead-reckons, and no heap after start-up.
#include <gtest/gtest.h>

#include <cmath>

#include "alloc_counter.hpp"
#include "common/angles.hpp"
#include "controller/vessel_controller.hpp"
#include "model/vessel_model.hpp"

namespace usv::ctl::estimator_test {
namespace {

using est::MeasurementKind;

VesselControllerSettings leader_settings() {
  VesselControllerSettings s;
  s.control.period_s = 0.1;
  s.control.q_diagonal << 1000, 1000, 1000, 1000, 100, 100, 100, 100;
  s.control.leader_path = LeaderPath::line(Eigen::Vector2d(0.0, 4.0), Eigen::Vector2d(0.8, 0.32));
  s.leader = true;
  s.estimator = est::EkfSettings{};
  return s;
}

/// The measurements of the standard set at time t_s of the truth chi (no noise, their declared
/// variances), pushed as if received now; GNSS (position, SOG, COG) only when gnss.
void push_truth(VesselController& c, const State& chi, double t_s, bool gnss) {
  const auto push = [&c, t_s](MeasurementKind kind, double value, double sigma) {
    est::Measurement m;
    m.kind = kind;
    m.time_s = t_s;
    m.value = value;
    m.variance = sigma * sigma;
    EXPECT_EQ(c.push_measurement(m), est::PushStatus::kAccepted) << est::kind_name(kind) << " at " << t_s;
  };
  if (gnss) {
    push(MeasurementKind::kPositionNorth, chi[kX], 0.01);
    push(MeasurementKind::kPositionEast, chi[kY], 0.01);
    const Eigen::Vector2d v = earth_velocity_mps(chi);
    push(MeasurementKind::kSpeedOverGround, v.norm(), 0.05);
    if (v.norm() > 0.3) push(MeasurementKind::kCourseOverGround, std::atan2(v.y(), v.x()), 0.001);
  }
  push(MeasurementKind::kHeading, wrap_angle_rad(chi[kPsi]), 0.005);
  push(MeasurementKind::kAttitudeRoll, chi[kPhi], 0.0035);
  push(MeasurementKind::kAttitudeYaw, wrap_angle_rad(chi[kPsi]), 0.017);
  push(MeasurementKind::kRateOfTurn, chi[kR] * std::cos(chi[kPhi]), 0.001);
  push(MeasurementKind::kRollRate, chi[kP], 0.001);
}

TEST(VesselControllerEstimator, WithoutOneNothingIsBufferedAndTheHealthIsUninitialized) {
  VesselControllerSettings s = leader_settings();
  s.estimator.reset();
  VesselController c(s);
  EXPECT_EQ(c.estimator(), nullptr);
  EXPECT_FALSE(c.start_estimator(0.0));
  EXPECT_EQ(c.push_measurement(est::Measurement{}), est::PushStatus::kNotStarted);
  EXPECT_EQ(c.advance_estimator(0.1).status, est::EstimatorHealth::kUninitialized);
}

TEST(VesselControllerEstimator, SteersByTheEstimateHoldsTheObserverWhileDeadReckoningWithoutHeap) {
  VesselController c(leader_settings());
  ASSERT_NE(c.estimator(), nullptr);
  ASSERT_TRUE(c.start_estimator(0.0));
  const VesselParams params;
  State truth = state_at_rest(3.0, 10.0, 0.0);
  const double h = 0.1;
  bool tracking = false;
  double worst_position_error_m = 0.0;
  Disturbance held = Disturbance::Zero();
  bool was_dead_reckoning = false;
  int held_steps = 0;
  usv::test::AllocationCounter counter;
  for (int k = 0; k <= 400; ++k) {
    const double t = k * h;
    // GNSS silent for measurement times in [25, 28) s: the estimator dead-reckons.
    push_truth(c, truth, t, !(t >= 25.0 - 1e-9 && t < 28.0 - 1e-9));
    const est::EstimatorHealthReport health = k == 0 ? c.estimator()->health() : c.advance_estimator(h);
    Input tau = Input::Zero();
    if (health.usable()) {
      const State& chi = c.estimator()->state();
      if (!tracking) c.restart(chi);
      tracking = true;
      const VesselStep& step = c.step(t, chi, h, nullptr);
      tau = step.tau;
      if (t > 20.0) {
        worst_position_error_m = std::max(worst_position_error_m, std::hypot(chi[kX] - truth[kX], chi[kY] - truth[kY]));
      }
      // While dead reckoning, and on the step after, d_hat stays what it was (held).
      if (health.dead_reckoning) {
        if (was_dead_reckoning) {
          EXPECT_EQ(step.estimate, held) << t;
          ++held_steps;
        }
        held = step.estimate;
      }
      was_dead_reckoning = health.dead_reckoning;
    }
    truth = rk4_step(params, truth, tau, DisturbanceSource{}, t, h);
  }
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_TRUE(tracking);
  // The 3 s outage with exact measurements: the dead reckoning holds the position within 0.1 m.
  EXPECT_LT(worst_position_error_m, 0.1);
  // 28 - 25 s less the 0.5 s before dead reckoning starts and the estimator's fusion delay.
  EXPECT_GE(held_steps, 20);
  // The leader follows its path: the estimate is good enough to steer by.
  const Eigen::Vector2d on_path(0.8 * 40.0, 0.32 * 40.0 + 4.0);
  EXPECT_LT((Eigen::Vector2d(truth[kX], truth[kY]) - on_path).norm(), 0.5);
}

}  // namespace
}  // namespace usv::ctl::estimator_test
