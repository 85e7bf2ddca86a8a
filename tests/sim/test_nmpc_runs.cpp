#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "formation/input_limits.hpp"
#include "nmpc_method.hpp"
#include "pid_method.hpp"
#include "simulation.hpp"

namespace usv::sim {
namespace {

class NmpcCase : public ::testing::TestWithParam<int> {};

/// Our variant as `usv-sim run --method nmpc` builds it.
NmpcOptions ours() {
  NmpcOptions options;
  options.observer_gains = ctl::observer_gains_scaled(kOursObserverGainScale);
  return options;
}

TEST_P(NmpcCase, HoldsTheFormationWithEveryInputInsideItsLimits) {
  const Scenario scenario = *paper_case(GetParam());
  NmpcMethod method(ours());
  const RunResult run = run_simulation(scenario, method);
  ASSERT_FALSE(run.diverged);
  const InputLimits limits;
  std::array<Input, kMaxVessels> previous;
  previous.fill(Input::Zero());
  for (const StepRecord& rec : run.records) {
    for (int i = 0; i < kPaperCaseVessels; ++i) {
      ASSERT_TRUE(rec.state[i].allFinite());
      ASSERT_TRUE(within_input_limits(limits, rec.tau[i], previous[i], 1e-9))
          << kVesselNames[i] << " at t = " << rec.t_s << ": " << rec.tau[i].transpose();
      previous[i] = rec.tau[i];
    }
  }
  for (int i = 0; i < kPaperCaseVessels; ++i) {
    const VesselMetrics& m = run.metrics[i];
    EXPECT_TRUE(m.converged) << kVesselNames[i];
    EXPECT_EQ(method.stats(i).not_optimal, 0) << kVesselNames[i];
    EXPECT_EQ(method.stats(i).fallbacks_after_5s, 0) << kVesselNames[i];
    // Acceptance of issue 4: at most 0.030 m for leaders and 0.060 m for followers.
    EXPECT_LE(m.msse_m, i == 0 ? 0.030 : 0.060) << kVesselNames[i];
  }
}

TEST_P(NmpcCase, HalvesThePidBaselinesSteadyError) {
  const Scenario scenario = *paper_case(GetParam());
  NmpcMethod nmpc(ours());
  PidMethod pid;
  const RunResult m1 = run_simulation(scenario, nmpc);
  const RunResult m2 = run_simulation(scenario, pid);
  for (int i = 0; i < kPaperCaseVessels; ++i) {
    EXPECT_LE(m1.metrics[i].msse_m, 0.5 * m2.metrics[i].msse_m) << kVesselNames[i];
  }
}

INSTANTIATE_TEST_SUITE_P(PaperCases, NmpcCase, ::testing::Values(1, 2, 3));

TEST(NmpcFormation, ThousandFormationStepsWithoutHeapAllocation) {
  // Three MPCs, three observers, the differentiator and the reference construction.
  const Scenario scenario = *paper_case(2);
  NmpcMethod method;
  method.reset(scenario);
  std::array<State, kMaxVessels> states = scenario.initial_states;
  std::array<Input, kMaxVessels> applied;
  applied.fill(Input::Zero());
  std::array<VesselCommand, kMaxVessels> commands;
  method.step(0.0, states, applied, commands);  // start-up
  usv::test::AllocationCounter counter;
  for (int k = 1; k <= 1000; ++k) {
    for (int i = 0; i < kPaperCaseVessels; ++i) {
      applied[i] = commands[i].tau;
      states[i] = rk4_step(scenario.vessels[i], states[i], applied[i], DisturbanceSource{}, 0.0, scenario.period_s);
    }
    method.step(k * scenario.period_s, states, applied, commands);
  }
  EXPECT_EQ(counter.allocations(), 0u);
}

}  // namespace
}  // namespace usv::sim
