// Issue 20: the firmware on the standard sensor set with its estimator (lock-step, `--sensors
// rtk`): the same MSSE as the offline run of the same seed, no failsafe, no heap after start, the
// sensors' frames only (no 130578, no 128259), and bad frames as the estimator's outliers.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "formation_method.hpp"
#include "lockstep_method.hpp"
#include "simulation.hpp"

namespace usv::sim::lockstep_sensors_test {
namespace {

SensingOptions rtk(std::uint64_t seed) {
  SensingOptions s;
  s.name = "rtk";
  s.profile = *shipped_profile("rtk");
  s.seed = seed;
  return s;
}

std::uint64_t allocations() { return usv::test::allocation_count(); }

/// Case 1 in lock-step on the rtk sensors (seed 1) with one fault the whole run: every vessel
/// converges without failsafe, within 0.25 m of MSSE.
void expect_converged_through(const char* fault, LockstepMethod& lockstep) {
  const Scenario scenario = *paper_case(1);
  const RunResult run = run_simulation(scenario, lockstep);
  ASSERT_FALSE(run.diverged) << fault;
  for (int i = 0; i < kPaperCaseVessels; ++i) {
    EXPECT_TRUE(run.metrics[i].converged) << fault << ", " << kVesselNames[i];
    EXPECT_LT(run.metrics[i].msse_m, 0.25) << fault << ", " << kVesselNames[i];
    EXPECT_EQ(lockstep.stats(i).failsafe_entries, 0) << fault << ", " << kVesselNames[i];
  }
}

LockstepOptions rtk_with_fault(const char* fault) {
  LockstepOptions options;
  options.sensing = rtk(1);
  std::string error;
  options.faults.push_back(*parse_fault(fault, error));
  return options;
}

TEST(LockstepSensors, MatchesTheOfflineRtkRunWithoutFailsafeOrHeap) {
  const Scenario scenario = *paper_case(1);
  MethodOptions offline_options;
  offline_options.sensing = rtk(3);
  const RunResult reference = run_simulation(scenario, *make_method("nmpc", offline_options));
  LockstepOptions options;
  options.sensing = rtk(3);
  options.allocation_count = &allocations;
  LockstepMethod lockstep(options);
  const RunResult run = run_simulation(scenario, lockstep);
  ASSERT_FALSE(run.diverged);
  for (int i = 0; i < kPaperCaseVessels; ++i) {
    EXPECT_NEAR(run.metrics[i].msse_m, reference.metrics[i].msse_m, 0.01) << kVesselNames[i];
    EXPECT_TRUE(run.metrics[i].converged) << kVesselNames[i];
    const LockstepVesselStats& st = lockstep.stats(i);
    EXPECT_EQ(st.failsafe_entries, 0) << kVesselNames[i];
    EXPECT_EQ(st.commands_rejected, 0) << kVesselNames[i];
    EXPECT_EQ(st.heap_allocations_after_start, 0) << kVesselNames[i];
    const fw::VesselLoop& loop = lockstep.app(i).loop();
    EXPECT_EQ(loop.counters().decode_errors, 0u) << kVesselNames[i];
    EXPECT_EQ(loop.counters().measurements_refused, 0u) << kVesselNames[i];
    // The standard set only: no log frame reached the estimator.
    const est::VesselEkf& ekf = *loop.controller().estimator();
    EXPECT_EQ(ekf.counters(est::MeasurementKind::kLogSurge).fused, 0u);
    EXPECT_EQ(ekf.counters(est::MeasurementKind::kSpeedThroughWater).fused, 0u);
    EXPECT_GT(ekf.counters(est::MeasurementKind::kPositionNorth).fused, 900u);
    EXPECT_GT(ekf.counters(est::MeasurementKind::kCourseOverGround).fused, 800u);
  }
  EXPECT_EQ(lockstep.sensor_encode_failures(), 0);
}

// One bit flipped in 5 % of the frames to the vessels, the whole run: outliers for the gates
// (and for the GNSS clock), not emergencies.
TEST(LockstepSensors, CorruptFramesAreRejectedOutliersAndEveryVesselConverges) {
  LockstepMethod lockstep(rtk_with_fault("corrupt:5"));
  expect_converged_through("corrupt:5", lockstep);
  for (int i = 0; i < kPaperCaseVessels; ++i) {
    const est::VesselEkf& ekf = *lockstep.app(i).loop().controller().estimator();
    std::uint32_t rejected = 0;
    for (int k = 0; k < est::kMeasurementKindCount; ++k) {
      rejected += ekf.counters(static_cast<est::MeasurementKind>(k)).rejected_by_gate;
    }
    EXPECT_GT(rejected, 50u) << kVesselNames[i];
    EXPECT_GT(lockstep.app(i).loop().gnss().rejected(), 0u) << kVesselNames[i];
  }
}

// 20 % of the frames lost both ways, the whole run: a 129029 (7 frames) arrives whole one time in
// five, its 129025 carries the fix the other times; commands the plant misses are held.
TEST(LockstepSensors, DroppedFramesLeaveEveryVesselConverged) {
  LockstepMethod lockstep(rtk_with_fault("drop:20"));
  expect_converged_through("drop:20", lockstep);
  for (int i = 0; i < kPaperCaseVessels; ++i) {
    EXPECT_GT(lockstep.stats(i).commands_missing, 100) << kVesselNames[i];
  }
}

}  // namespace
}  // namespace usv::sim::lockstep_sensors_test
