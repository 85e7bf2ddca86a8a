#include <gtest/gtest.h>

#include "article_reference.hpp"
#include "formation/input_limits.hpp"
#include "pid_method.hpp"
#include "simulation.hpp"

namespace usv::sim {
namespace {

class PidCase : public ::testing::TestWithParam<int> {};

TEST_P(PidCase, CompletesWithFiniteOutputsAndEveryInputInsideItsLimits) {
  const Scenario scenario = *paper_case(GetParam());
  PidMethod method;
  const RunResult run = run_simulation(scenario, method);
  ASSERT_FALSE(run.diverged);
  ASSERT_EQ(run.records.size(), static_cast<std::size_t>(std::lround(scenario.duration_s / scenario.period_s)) + 1);
  const InputLimits limits;
  std::array<Input, kMaxVessels> previous;
  previous.fill(Input::Zero());
  for (const StepRecord& rec : run.records) {
    for (int i = 0; i < kPaperCaseVessels; ++i) {
      ASSERT_TRUE(rec.state[i].allFinite()) << "t = " << rec.t_s;
      ASSERT_TRUE(rec.desired[i].allFinite()) << "t = " << rec.t_s;
      ASSERT_TRUE(within_input_limits(limits, rec.tau[i], previous[i], 1e-12))
          << kVesselNames[i] << " at t = " << rec.t_s << ": " << rec.tau[i].transpose();
      previous[i] = rec.tau[i];
    }
  }
  for (const VesselMetrics& m : run.metrics) {
    EXPECT_TRUE(std::isfinite(m.msse_m));
    EXPECT_TRUE(std::isfinite(m.rmse_m));
  }
}

TEST_P(PidCase, EveryVesselConvergesWithinOneAndAHalfTimesTheArticlesMethod2Time) {
  // Issue 21: a baseline as strong as the article's PID. Every vessel enters the 0.5 m band and
  // stays, within 1.5 x the article's Method 2 convergence time, and its mean steady error stays
  // at the article's Method 2 level (0.14-0.54 m) or below, with margin.
  const int case_id = GetParam();
  const Scenario scenario = *paper_case(case_id);
  PidMethod method;
  const RunResult run = run_simulation(scenario, method);
  for (int i = 0; i < kPaperCaseVessels; ++i) {
    const VesselMetrics& m = run.metrics[static_cast<std::size_t>(i)];
    const double limit_s = 1.5 * article_figures(case_id, "pid", i)->convergence_s;
    ASSERT_TRUE(m.converged) << kVesselNames[i];
    EXPECT_LE(*m.convergence_s, limit_s) << kVesselNames[i];
    EXPECT_LT(m.msse_m, 0.35) << kVesselNames[i];
  }
}

INSTANTIATE_TEST_SUITE_P(PaperCases, PidCase, ::testing::Values(1, 2, 3));

TEST(Simulation, SubstepsNeverExceedTenMilliseconds) {
  for (double period : {0.05, 0.1, 0.2, 0.25}) {
    Scenario s = *paper_case(1);
    s.period_s = period;
    s.duration_s = 1.0;
    PidMethod method;
    const RunResult run = run_simulation(s, method);
    EXPECT_LE(period / run.substeps_per_period, 0.01 + 1e-12);
  }
}

TEST(Simulation, FollowerErrorUsesTheLeadersActualPose) {
  const Scenario s = *paper_case(1);
  std::array<State, kMaxVessels> states;
  states.fill(State::Zero());
  states[0][kX] = 10.0;
  states[0][kPsi] = std::acos(0.0);  // heading east
  states[1][kX] = 4.0;               // L_1 = [-3, 6]: slot at x = 10 - 6, y = -3
  states[1][kY] = -3.0;
  std::array<Eigen::Vector2d, kMaxVessels> ref;
  std::array<double, kMaxVessels> err{};
  formation_errors(s, 0.0, states, ref, err);
  EXPECT_NEAR(err[1], 0.0, 1e-12);
  EXPECT_NEAR(ref[0].y(), 4.0, 1e-12);  // leader's path at t = 0
}

}  // namespace
}  // namespace usv::sim
