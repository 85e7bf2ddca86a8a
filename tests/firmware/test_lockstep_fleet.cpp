// Lock-step with fleets of any size and any period: the firmware of every vessel, over the
// in-memory bus, against the offline run of the same scenario (the vessel controller is one
// object in both: ctl::VesselController).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "formation_method.hpp"
#include "lockstep_method.hpp"
#include "scenario_file.hpp"
#include "simulation.hpp"

namespace usv::sim {
namespace {

struct LockstepAgainstOffline {
  RunResult offline;
  RunResult lockstep;
};

LockstepAgainstOffline expect_lockstep_matches_offline(const Scenario& s, double tolerance_m) {
  std::unique_ptr<FormationMethod> offline = make_method("nmpc");
  LockstepAgainstOffline runs{run_simulation(s, *offline), {}};
  LockstepMethod lockstep;
  runs.lockstep = run_simulation(s, lockstep);
  const RunResult& run = runs.lockstep;
  const RunResult& reference = runs.offline;
  EXPECT_FALSE(run.diverged);
  for (int i = 0; i < s.vessel_count(); ++i) {
    EXPECT_NEAR(run.metrics[i].msse_m, reference.metrics[i].msse_m, tolerance_m) << kVesselNames[i];
    EXPECT_TRUE(run.metrics[i].converged) << kVesselNames[i];
    EXPECT_EQ(lockstep.stats(i).failsafe_entries, 0) << kVesselNames[i];
    EXPECT_EQ(lockstep.stats(i).commands_missing, 0) << kVesselNames[i];
  }
  return runs;
}

/// How far apart vessel i's positions are in the two runs, over every control instant.
struct TrackDistance {
  double max_m = 0.0;
  double rms_m = 0.0;
};

TrackDistance track_distance(const RunResult& a, const RunResult& b, int i) {
  TrackDistance d;
  const std::size_t n = std::min(a.records.size(), b.records.size());
  double sum_m2 = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double e = (a.records[k].state[i].head<2>() - b.records[k].state[i].head<2>()).norm();
    d.max_m = std::max(d.max_m, e);
    sum_m2 += e * e;
  }
  d.rms_m = n > 0 ? std::sqrt(sum_m2 / static_cast<double>(n)) : 0.0;
  return d;
}

Scenario shipped(const char* file) {
  std::string error;
  const auto s = load_scenario_file(std::string(USV_SCENARIO_DIR) + "/" + file, error);
  EXPECT_TRUE(s.has_value()) << error;
  return s.value_or(Scenario{});
}

TEST(LockstepFleet, AtHalfThePeriodTheFirmwarePlansWhatTheSimulatorPlans) {
  // Below 0.075 s both plan 40 steps (ctl::horizon_for). Checked without the separation rows:
  // with them, rows bind in the transient and the rudder's bang-bang choices part the runs by a
  // few mm from the codec's quantization alone (docs/separation.md), which would hide a horizon
  // mismatch. Case 2, not case 1: at this period case 1's follower1 has an episode (its slot,
  // inside the leader's start-up turn, slows to 0.15 m/s and its course turns by pi) whose
  // outcome the codec's quantization decides, 0.3 m apart today and up to 4.5 m with other leader
  // settings (docs/mpc.md). Measured here: MSSE within 0.11 mm, the leader's track within 5.3 mm,
  // the followers' within 5.4 mm RMS; with the firmware planning 20 steps, 1.21 mm, 33 mm and
  // 20 / 16 mm.
  Scenario s = *paper_case(2);
  s.period_s = 0.05;
  s.separation_m = 0.0;
  const LockstepAgainstOffline runs = expect_lockstep_matches_offline(s, 0.001);
  EXPECT_LE(track_distance(runs.lockstep, runs.offline, 0).max_m, 0.02) << "leader";
  for (int i = 1; i < s.vessel_count(); ++i) {
    EXPECT_LE(track_distance(runs.lockstep, runs.offline, i).rms_m, 0.01) << kVesselNames[i];
  }
}

TEST(LockstepFleet, AtHalfThePeriodWithSeparationRowsTheFirmwareFollowsTheSimulator) {
  // Case 1 with the rows: within 0.01 m of MSSE, as the other fleets (3.3 mm when first measured).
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
