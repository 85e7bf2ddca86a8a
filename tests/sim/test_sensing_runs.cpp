// Issue 20: the article's cases steered by the onboard estimator on the `rtk` sensors: every
// vessel converges; a 5 s GNSS outage is dead-reckoned without failsafe and the formation is back
// in the band within 20 s of the fixes returning; a 30 s one reaches the failsafe.
#include <gtest/gtest.h>

#include <cmath>

#include "formation_method.hpp"
#include "nmpc_method.hpp"
#include "simulation.hpp"

namespace usv::sim::sensing_runs_test {
namespace {

NmpcOptions rtk_options(double outage_start_s = 1e300, double outage_s = 0.0) {
  NmpcOptions o;
  SensingOptions s;
  s.profile = *shipped_profile("rtk");
  s.gnss_outage_start_s = outage_start_s;
  s.gnss_outage_end_s = outage_start_s + outage_s;
  o.sensing = s;
  o.observer_gains = ctl::observer_gains_scaled(ctl::default_observer_gain_scale(o.variant, true));
  return o;
}

class SensingCase : public ::testing::TestWithParam<int> {};

TEST_P(SensingCase, EveryVesselConvergesOnTheEstimate) {
  const Scenario scenario = *paper_case(GetParam());
  NmpcMethod method(rtk_options());
  const RunResult run = run_simulation(scenario, method);
  ASSERT_FALSE(run.diverged);
  for (int i = 0; i < scenario.vessel_count(); ++i) {
    EXPECT_TRUE(run.metrics[i].converged) << kVesselNames[i];
    const EstimationStats& st = method.estimation_stats(i);
    EXPECT_EQ(st.failsafe_steps_in_run, 0) << kVesselNames[i];
    // The estimate against the truth: centimetres, not the sensors' metres of a bad wiring.
    EXPECT_LT(std::sqrt(st.squared_error_sum[kX] / st.steps), 0.03) << kVesselNames[i];
    EXPECT_LT(std::sqrt(st.squared_error_sum[kPsi] / st.steps), 0.01) << kVesselNames[i];
    // The NEES at every step from kNeesFromS to the end (the horizon one period behind), each a
    // finite, positive number.
    EXPECT_EQ(st.nees.size(), static_cast<std::size_t>(std::lround((scenario.duration_s - kNeesFromS) / scenario.period_s)))
        << kVesselNames[i];
    for (double x : st.nees) ASSERT_TRUE(std::isfinite(x) && x > 0.0) << kVesselNames[i];
  }
}

INSTANTIATE_TEST_SUITE_P(PaperCases, SensingCase, ::testing::Values(1, 2, 3));

TEST(SensingOutage, FiveSecondsDeadReckonedAndBackInTheBandWithinTwentySeconds) {
  const Scenario scenario = *paper_case(1);
  const double start_s = 40.0, end_s = 45.0;
  NmpcMethod method(rtk_options(start_s, end_s - start_s));
  const RunResult run = run_simulation(scenario, method);
  ASSERT_FALSE(run.diverged);
  for (int i = 0; i < scenario.vessel_count(); ++i) {
    const EstimationStats& st = method.estimation_stats(i);
    EXPECT_EQ(st.failsafe_steps_in_run, 0) << kVesselNames[i];
    EXPECT_GT(st.dead_reckoning_steps, 30) << kVesselNames[i];
    // Reported, and as large as the filter said it could be (within 3 sigma).
    EXPECT_GE(st.outage_end_position_error_m, 0.0) << kVesselNames[i];
    EXPECT_LT(st.outage_end_position_error_m, 3.0 * st.outage_end_position_sigma_m) << kVesselNames[i];
    double last_outside_s = end_s;
    for (const StepRecord& r : run.records) {
      if (r.t_s >= end_s && !(r.error_m[static_cast<std::size_t>(i)] < scenario.band_m)) last_outside_s = r.t_s;
    }
    EXPECT_LT(last_outside_s, end_s + 20.0) << kVesselNames[i];
  }
}

TEST(SensingOutage, ThirtySecondsReachTheFailsafe) {
  const Scenario scenario = *paper_case(1);
  NmpcMethod method(rtk_options(40.0, 30.0));
  const RunResult run = run_simulation(scenario, method);
  for (int i = 0; i < scenario.vessel_count(); ++i) {
    const EstimationStats& st = method.estimation_stats(i);
    EXPECT_GT(st.first_failsafe_s, 40.0) << kVesselNames[i];
    EXPECT_LT(st.first_failsafe_s, 70.0) << kVesselNames[i];
    EXPECT_GT(st.failsafe_steps_in_run, 0) << kVesselNames[i];
  }
}

}  // namespace
}  // namespace usv::sim::sensing_runs_test
