// Fleets beyond the article's three vessels, offline (Method 1): the shipped scenarios of
// sim_host/scenarios/ (docs/scenarios.md, "Fleets").
#include <gtest/gtest.h>

#include "nmpc_method.hpp"
#include "scenario_file.hpp"
#include "formation/formation_geometry.hpp"
#include "model/vessel_model.hpp"
#include "simulation.hpp"

namespace usv::sim {
namespace {

Scenario shipped(const char* file) {
  std::string error;
  const auto s = load_scenario_file(std::string(USV_SCENARIO_DIR) + "/" + file, error);
  EXPECT_TRUE(s.has_value()) << error;
  return s.value_or(Scenario{});
}

RunResult run_nmpc(const Scenario& s) {
  NmpcOptions options;
  options.observer_gains = ctl::observer_gains_scaled(kOursObserverGainScale);
  NmpcMethod method(options);
  return run_simulation(s, method);
}

TEST(FleetRuns, AWedgeOfFiveConvergesWithEveryFollowerUnderEightCentimetres) {
  const Scenario s = shipped("wedge5.scn");
  ASSERT_EQ(s.vessel_count(), 5);
  const RunResult run = run_nmpc(s);
  ASSERT_FALSE(run.diverged);
  for (int i = 0; i < s.vessel_count(); ++i) {
    EXPECT_TRUE(run.metrics[i].converged) << kVesselNames[i];
    if (i > 0) {
      EXPECT_LE(run.metrics[i].msse_m, 0.08) << kVesselNames[i];
    }
  }
  // The error is measured against each follower's own slot (its offset, not another's).
  const StepRecord& last = run.records.back();
  for (int j = 0; j < s.followers; ++j) {
    const Eigen::Vector2d leader(last.state[0][kX], last.state[0][kY]);
    const Eigen::Vector2d slot = leader + rotation(last.state[0][kPsi]) * s.offsets_body_m[j];
    EXPECT_NEAR((last.metric_reference_m[j + 1] - slot).norm(), 0.0, 1e-12) << j;
  }
}

TEST(FleetRuns, AHeavierMoreDampedFollowerConverges) {
  const Scenario s = shipped("heavy_follower.scn");
  ASSERT_DOUBLE_EQ(s.vessels[2].mass_kg, 1.5 * VesselParams{}.mass_kg);
  const RunResult run = run_nmpc(s);
  ASSERT_FALSE(run.diverged);
  for (int i = 0; i < s.vessel_count(); ++i) {
    EXPECT_TRUE(run.metrics[i].converged) << kVesselNames[i];
    EXPECT_LE(run.metrics[i].msse_m, 0.06) << kVesselNames[i];
  }
  // The heavy vessel's plant is really heavier: the same commands move it less than its twin.
  const VesselParams light, heavy = s.vessels[2];
  const Input push(20.0, 0.0, 0.0);
  const State a = rk4_step(light, State::Zero(), push, DisturbanceSource{}, 0.0, 1.0);
  const State b = rk4_step(heavy, State::Zero(), push, DisturbanceSource{}, 0.0, 1.0);
  EXPECT_LT(b[kU], 0.8 * a[kU]);
}

TEST(FleetRuns, AfterAFormationChangeEveryFollowerIsBackInTheBandWithinThirtySeconds) {
  const Scenario s = shipped("reconfigure.scn");
  ASSERT_TRUE(s.reconfigure.has_value());
  const double change_s = s.reconfigure->at_s;
  const RunResult run = run_nmpc(s);
  ASSERT_FALSE(run.diverged);
  for (int i = 1; i < s.vessel_count(); ++i) {
    // In the band before the change, out of it right after (the slot moved), and back within 30 s
    // to stay there until the end.
    double last_out_s = -1.0;
    bool in_before = false, out_after = false;
    for (const StepRecord& r : run.records) {
      const bool in = r.error_m[i] < s.band_m;
      if (r.t_s > change_s - 1.0 && r.t_s < change_s) in_before = in_before || in;
      if (r.t_s >= change_s && !in) {
        out_after = true;
        last_out_s = r.t_s;
      }
    }
    EXPECT_TRUE(in_before) << kVesselNames[i];
    EXPECT_TRUE(out_after) << kVesselNames[i];
    EXPECT_LT(last_out_s - change_s, 30.0) << kVesselNames[i];
    EXPECT_TRUE(run.metrics[i].converged) << kVesselNames[i];
  }
}

/// The followers' new slots lie across each other's path and the leader's wake: each crosses, and
/// no pair comes closer than the safe distance (without the rows: 0.73 and 0.66 m).
class CrossingScenario : public ::testing::TestWithParam<const char*> {};

TEST_P(CrossingScenario, EveryFollowerReachesItsNewSlotAndNoPairComesBelowTheSafeDistance) {
  const Scenario s = shipped(GetParam());
  ASSERT_TRUE(s.reconfigure.has_value());
  ASSERT_EQ(s.separation_m, 2.5);
  const RunResult run = run_nmpc(s);
  ASSERT_FALSE(run.diverged);
  for (int i = 0; i < s.vessel_count(); ++i) {
    EXPECT_TRUE(run.metrics[i].converged) << kVesselNames[i];
    EXPECT_LT(run.metrics[i].final_error_m, s.band_m) << kVesselNames[i];
  }
  // The slots really swapped sides: the new offsets' lateral (y) parts have the other sign.
  for (int j = 0; j < s.followers; ++j) {
    EXPECT_LT(s.offsets_body_m[j].y() * (s.reconfigure->offsets_body_m[j].y()), 0.0) << j;
  }
  ASSERT_TRUE(run.separation.min_m.has_value());
  EXPECT_GE(*run.separation.min_m, s.separation_m) << "closest at " << run.separation.at_s << " s";
  EXPECT_EQ(run.separation.time_below_s, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Separation, CrossingScenario,
                         ::testing::Values("swap_sides.scn", "abreast_to_column_crossed.scn"));

}  // namespace
}  // namespace usv::sim
