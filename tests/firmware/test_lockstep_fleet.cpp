// Lock-step with fleets of any size and any period: the firmware of every vessel, over the
// in-memory bus, against the offline run of the same scenario (the vessel controller is one
// object in both: ctl::VesselController).
#include <gtest/gtest.h>

#include "formation_method.hpp"
#include "lockstep_method.hpp"
#include "scenario_file.hpp"
#include "simulation.hpp"

namespace usv::sim {
namespace {

void expect_lockstep_matches_offline(const Scenario& s, double tolerance_m) {
  std::unique_ptr<FormationMethod> offline = make_method("nmpc");
  const RunResult reference = run_simulation(s, *offline);
  LockstepMethod lockstep;
  const RunResult run = run_simulation(s, lockstep);
  ASSERT_FALSE(run.diverged);
  for (int i = 0; i < s.vessel_count(); ++i) {
    EXPECT_NEAR(run.metrics[i].msse_m, reference.metrics[i].msse_m, tolerance_m) << kVesselNames[i];
    EXPECT_TRUE(run.metrics[i].converged) << kVesselNames[i];
    EXPECT_EQ(lockstep.stats(i).failsafe_entries, 0) << kVesselNames[i];
    EXPECT_EQ(lockstep.stats(i).commands_missing, 0) << kVesselNames[i];
  }
}

Scenario shipped(const char* file) {
  std::string error;
  const auto s = load_scenario_file(std::string(USV_SCENARIO_DIR) + "/" + file, error);
  EXPECT_TRUE(s.has_value()) << error;
  return s.value_or(Scenario{});
}

TEST(LockstepFleet, AtHalfThePeriodTheFirmwarePlansWhatTheSimulatorPlans) {
  // Below 0.075 s both plan 40 steps (ctl::horizon_for); when the firmware planned 20 the two
  // were 0.004 m apart here. Checked without the separation rows: with them, rows bind in this
  // transient and the rudder's bang-bang choices part the runs by a few mm from the codec's
  // quantization alone (docs/separation.md), which would hide a horizon mismatch.
  Scenario s = *paper_case(1);
  s.period_s = 0.05;
  s.separation_m = 0.0;
  expect_lockstep_matches_offline(s, 0.001);
}

TEST(LockstepFleet, AtHalfThePeriodWithSeparationRowsTheFirmwareFollowsTheSimulator) {
  // The same with the rows: within 0.01 m of MSSE, as the other fleets (measured: 3.3 mm).
  Scenario s = *paper_case(1);
  s.period_s = 0.05;
  ASSERT_GT(s.separation_m, 0.0);
  expect_lockstep_matches_offline(s, 0.01);
}

TEST(LockstepFleet, FiveFirmwareLoopsHoldTheWedgeAsOffline) { expect_lockstep_matches_offline(shipped("wedge5.scn"), 0.01); }

TEST(LockstepFleet, AHeavyFollowersFirmwareUsesItsOwnModel) {
  expect_lockstep_matches_offline(shipped("heavy_follower.scn"), 0.01);
}

TEST(LockstepFleet, TheFormationChangeReachesEveryFirmware) { expect_lockstep_matches_offline(shipped("reconfigure.scn"), 0.01); }

}  // namespace
}  // namespace usv::sim
