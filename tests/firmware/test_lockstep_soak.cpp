// The soak (docs/firmware.md): 300 s of case 2 with a random fault every 50 s, seed 7. Every
// fault must be followed by recovery, no command may be non-finite, and no loop cycle after
// the first may allocate.
#include <gtest/gtest.h>

#include <map>

#include "alloc_counter.hpp"
#include "lockstep_method.hpp"
#include "lockstep_soak.hpp"
#include "simulation.hpp"

namespace usv::sim {
namespace {

TEST(LockstepSoak, ScheduleIsReproducibleAndInsideTheRun) {
  SoakSettings s;
  s.seed = 7;
  const std::vector<LockstepFault> a = random_fault_schedule(s, 3600.0);
  const std::vector<LockstepFault> b = random_fault_schedule(s, 3600.0);
  ASSERT_EQ(a.size(), 59u);  // 30, 90, ..., 3510: each with its 10 s + 20 s + 10 s inside 3600 s
  std::map<FaultKind, int> kinds;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].kind, b[k].kind);
    EXPECT_DOUBLE_EQ(a[k].duration_s, b[k].duration_s);
    EXPECT_DOUBLE_EQ(a[k].start_s, 30.0 + 60.0 * static_cast<double>(k));
    EXPECT_GE(a[k].duration_s, 2.0);
    EXPECT_LE(a[k].duration_s, 10.0);
    EXPECT_LE(a[k].end_s() + 20.0 + a[k].duration_s, 3600.0);
    ++kinds[a[k].kind];
  }
  EXPECT_EQ(kinds.size(), 8u) << "an hour of faults exercises every kind";
  s.seed = 8;
  const std::vector<LockstepFault> c = random_fault_schedule(s, 3600.0);
  bool differs = false;
  for (std::size_t k = 0; k < a.size(); ++k) differs = differs || c[k].kind != a[k].kind || c[k].duration_s != a[k].duration_s;
  EXPECT_TRUE(differs) << "another seed, another schedule";
}

TEST(LockstepSoak, EveryRandomFaultIsFollowedByRecoveryWithoutAllocation) {
  Scenario scenario = *paper_case(2);
  scenario.duration_s = 300.0;
  SoakSettings soak;
  soak.seed = 7;
  soak.every_s = 50.0;
  LockstepOptions options;
  options.faults = random_fault_schedule(soak, scenario.duration_s);
  options.allocation_count = &usv::test::allocation_count;
  ASSERT_EQ(options.faults.size(), 5u);  // 30, 80, ..., 230 s
  LockstepMethod lockstep(options);
  const RunResult run = run_simulation(scenario, lockstep);
  ASSERT_FALSE(run.diverged);
  for (const FaultOutcome& o : fault_outcomes(run, lockstep.status_history(), options.faults, scenario.band_m,
                                               soak.recovery_s)) {
    EXPECT_TRUE(o.recovered) << to_string(o.fault.kind) << " at " << o.fault.start_s << " s for " << o.fault.duration_s
                             << " s";
  }
  for (int i = 0; i < kPaperCaseVessels; ++i) {
    EXPECT_EQ(lockstep.stats(i).commands_rejected, 0) << kVesselNames[i];
    EXPECT_EQ(lockstep.stats(i).heap_allocations_after_start, 0) << kVesselNames[i];
    EXPECT_GT(lockstep.stats(i).cycles, 2900) << kVesselNames[i];
  }
}

}  // namespace
}  // namespace usv::sim
