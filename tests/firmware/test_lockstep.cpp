#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "formation_method.hpp"
#include "lockstep_method.hpp"
#include "simulation.hpp"

namespace usv::sim {
namespace {

using can::ControllerMode;
using can::FailsafeReason;

std::unique_ptr<FormationMethod> offline_nmpc() { return make_method("nmpc"); }

class LockstepCase : public ::testing::TestWithParam<int> {};

// The whole chain through the bus reproduces the offline run of the same case.
TEST_P(LockstepCase, ReproducesTheOfflineRunWithoutFailsafe) {
  const Scenario scenario = *paper_case(GetParam());
  std::unique_ptr<FormationMethod> offline = offline_nmpc();
  const RunResult reference = run_simulation(scenario, *offline);
  LockstepMethod lockstep;
  const RunResult run = run_simulation(scenario, lockstep);
  ASSERT_FALSE(run.diverged);
  for (int i = 0; i < kPaperCaseVessels; ++i) {
    EXPECT_NEAR(run.metrics[i].msse_m, reference.metrics[i].msse_m, 0.01) << kVesselNames[i];
    EXPECT_TRUE(run.metrics[i].converged) << kVesselNames[i];
    const LockstepVesselStats& st = lockstep.stats(i);
    EXPECT_EQ(st.failsafe_entries, 0) << kVesselNames[i];
    EXPECT_EQ(st.commands_rejected, 0) << kVesselNames[i];
    EXPECT_EQ(st.commands_missing, 0) << kVesselNames[i];
    EXPECT_EQ(st.not_optimal, 0) << kVesselNames[i];
    EXPECT_EQ(st.cycles, static_cast<long>(run.records.size())) << kVesselNames[i];
  }
  EXPECT_EQ(lockstep.sensor_encode_failures(), 0);
}

INSTANTIATE_TEST_SUITE_P(PaperCases, LockstepCase, ::testing::Values(1, 2, 3));

struct FaultCase {
  const char* spec;
  std::set<FailsafeReason> reasons;  ///< documented reasons (docs/firmware.md); empty: no failsafe at all
  std::set<int> vessels;             ///< vessels that must report one of them
};

void PrintTo(const FaultCase& c, std::ostream* os) { *os << c.spec; }

class LockstepFaultCase : public ::testing::TestWithParam<FaultCase> {};

TEST_P(LockstepFaultCase, LeadsToTheDocumentedReasonAndBackToTracking) {
  const FaultCase& fc = GetParam();
  std::string error;
  const std::optional<LockstepFault> fault = parse_fault(fc.spec, error);
  ASSERT_TRUE(fault) << error;
  Scenario scenario = *paper_case(1);
  scenario.duration_s = 80.0;
  LockstepOptions options;
  options.faults = {*fault};
  LockstepMethod lockstep(options);
  const RunResult run = run_simulation(scenario, lockstep);
  ASSERT_FALSE(run.diverged);

  std::array<std::set<FailsafeReason>, kMaxVessels> seen;
  for (const StatusRecord& r : lockstep.status_history()) {
    if (r.status.mode == ControllerMode::kFailsafe) seen[static_cast<std::size_t>(r.vessel)].insert(r.status.reason);
  }
  for (int i = 0; i < kPaperCaseVessels; ++i) {
    EXPECT_EQ(lockstep.stats(i).commands_rejected, 0) << kVesselNames[i];
    for (FailsafeReason reason : seen[static_cast<std::size_t>(i)]) {
      // A leader in failsafe stops broadcasting: its followers then report the leader as stale.
      const bool leader_down = i > 0 && fc.vessels.count(0) && reason == FailsafeReason::kLeaderStale;
      EXPECT_TRUE(fc.reasons.count(reason) || leader_down) << kVesselNames[i] << " reported " << can::to_string(reason);
    }
    if (fc.vessels.count(i)) {
      EXPECT_FALSE(seen[static_cast<std::size_t>(i)].empty()) << kVesselNames[i] << " never entered failsafe";
    }
  }
  // Converged again within 20 s of the fault's end, and tracking from there on.
  const double back_by_s = fault->end_s() + 20.0;
  for (const StepRecord& rec : run.records) {
    if (rec.t_s < back_by_s) continue;
    for (int i = 0; i < kPaperCaseVessels; ++i) {
      ASSERT_LT(rec.error_m[static_cast<std::size_t>(i)], scenario.band_m) << kVesselNames[i] << " at " << rec.t_s;
    }
  }
  for (const StatusRecord& r : lockstep.status_history()) {
    if (r.t_s >= back_by_s) {
      ASSERT_EQ(r.status.mode, ControllerMode::kTracking) << kVesselNames[r.vessel] << " at " << r.t_s;
    }
  }
}

using R = FailsafeReason;
INSTANTIATE_TEST_SUITE_P(
    Faults, LockstepFaultCase,
    ::testing::Values(
        FaultCase{"gnss-outage:30:2", {R::kPositionStale}, {0, 1, 2}},
        FaultCase{"gnss-outage:30:2:1", {R::kPositionStale}, {1}},
        FaultCase{"attitude-outage:30:2", {R::kAttitudeStale}, {0, 1, 2}},
        // Longer than link.failsafe_after_s (5 s): degraded after 1 s, failsafe after 5 s.
        FaultCase{"leader-outage:30:8", {R::kLeaderStale}, {1, 2}},
        FaultCase{"nan:30:2", {R::kSensorNotFinite}, {0, 1, 2}},
        FaultCase{"corrupt:20:30:2",
                  {R::kSensorOutOfRange, R::kSensorNotFinite, R::kLeaderInvalid, R::kLeaderStale, R::kPositionStale,
                   R::kAttitudeStale, R::kRateOfTurnStale, R::kSpeedStale, R::kRollRateStale},
                  {0, 1, 2}},
        FaultCase{"drop:2:30:10",
                  {R::kLeaderStale, R::kPositionStale, R::kAttitudeStale, R::kRateOfTurnStale, R::kSpeedStale,
                   R::kRollRateStale},
                  {}},
        FaultCase{"unknown-source:30:5", {}, {}}, FaultCase{"duplicate-fast:50:30:5", {}, {}}));

// A leader outage shorter than link.failsafe_after_s (5 s) and longer than
// link.degraded_after_s (1 s): the followers hold their course (docs/link.md, "Degradation"),
// report tracking with the reason leader_stale, never enter failsafe, and rejoin.
TEST(LockstepFaults, AShortLeaderOutageDegradesTheFollowersWithoutFailsafe) {
  std::string error;
  Scenario scenario = *paper_case(1);
  scenario.duration_s = 70.0;
  LockstepOptions options;
  options.faults = {*parse_fault("leader-outage:30:3", error)};
  LockstepMethod lockstep(options);
  const RunResult run = run_simulation(scenario, lockstep);
  ASSERT_FALSE(run.diverged);
  std::array<double, kMaxVessels> first_degraded_s = filled<double, kMaxVessels>(1e9);
  std::array<double, kMaxVessels> last_degraded_s = filled<double, kMaxVessels>(-1.0);
  for (const StatusRecord& r : lockstep.status_history()) {
    EXPECT_EQ(r.status.mode, ControllerMode::kTracking) << kVesselNames[r.vessel] << " at " << r.t_s;
    if (r.status.reason != FailsafeReason::kLeaderStale) continue;
    const auto v = static_cast<std::size_t>(r.vessel);
    first_degraded_s[v] = std::min(first_degraded_s[v], r.t_s);
    last_degraded_s[v] = std::max(last_degraded_s[v], r.t_s);
  }
  EXPECT_EQ(last_degraded_s[0], -1.0) << "the leader is never degraded";
  for (int i = 1; i < kPaperCaseVessels; ++i) {
    const auto v = static_cast<std::size_t>(i);
    EXPECT_EQ(lockstep.stats(i).failsafe_entries, 0) << kVesselNames[i];
    // Degraded once the held trajectory is 1 s old, until the first datagram after the outage.
    EXPECT_NEAR(first_degraded_s[v], 31.0, 0.15) << kVesselNames[i];
    EXPECT_NEAR(last_degraded_s[v], 33.0, 0.15) << kVesselNames[i];
    EXPECT_GT(lockstep.app(i).counters().degraded_cycles, 15u) << kVesselNames[i];
  }
  for (const StepRecord& rec : run.records) {
    if (rec.t_s < 53.0) continue;
    for (int i = 0; i < kPaperCaseVessels; ++i) {
      ASSERT_LT(rec.error_m[static_cast<std::size_t>(i)], scenario.band_m) << kVesselNames[i] << " at " << rec.t_s;
    }
  }
}

// The fleet link under attack (docs/link.md, "Attacks"): forged and replayed datagrams on the air
// are refused and counted, none accepted, and the formation is the clean run's.
TEST(LockstepLink, ForgedAndReplayedDatagramsAreRefusedCountedAndChangeNothing) {
  std::string error;
  const Scenario scenario = *paper_case(1);
  LockstepMethod clean;
  const RunResult base = run_simulation(scenario, clean);
  for (const char* spec : {"link-forge:10:80", "link-replay:10:80"}) {
    LockstepOptions options;
    options.faults = {*parse_fault(spec, error)};
    LockstepMethod attacked(options);
    const RunResult run = run_simulation(scenario, attacked);
    ASSERT_FALSE(run.diverged) << spec;
    for (int i = 0; i < kPaperCaseVessels; ++i) {
      const auto k = static_cast<std::size_t>(i);
      EXPECT_NEAR(run.metrics[k].msse_m, base.metrics[k].msse_m, 0.01) << spec << " " << kVesselNames[i];
      const link::ReceiverCounters& r = attacked.app(i).loop().link()->receiver_counters();
      const link::ReceiverCounters& c = clean.app(i).loop().link()->receiver_counters();
      EXPECT_EQ(r.accepted, c.accepted) << spec << " " << kVesselNames[i] << ": nothing of the attacker's accepted";
      EXPECT_GT(r.total() - r.accepted, 700u) << spec << " " << kVesselNames[i] << ": its datagrams counted";
      if (std::string(spec).rfind("link-forge", 0) == 0) {
        EXPECT_GE(r.bad_mac, 2400u) << kVesselNames[i];
        EXPECT_GE(r.malformed, 800u) << kVesselNames[i];
      } else if (i > 0) {
        EXPECT_GE(r.replayed + r.too_old, 1600u) << kVesselNames[i];
      }
      EXPECT_EQ(attacked.stats(i).failsafe_entries, 0) << spec << " " << kVesselNames[i];
    }
  }
}

// Vessel computers whose clocks disagree (seconds apart, drifting 50 ppm) age datagrams by GNSS
// time all the same: the formation is the one of agreeing clocks.
TEST(LockstepLink, OffsetAndDriftingVesselClocksDoNotMatter) {
  const Scenario scenario = *paper_case(3);
  LockstepMethod same;
  const RunResult base = run_simulation(scenario, same);
  LockstepOptions options;
  options.clock_offset_ns = filled<std::int64_t, kMaxVessels>(0);
  options.clock_offset_ns[0] = 3'700'000'000;
  options.clock_offset_ns[1] = -12'300'000'000;
  options.clock_offset_ns[2] = 41'000'000;
  options.clock_drift_ppm[1] = 50.0;
  options.clock_drift_ppm[2] = -50.0;
  LockstepMethod offset(options);
  const RunResult run = run_simulation(scenario, offset);
  for (int i = 0; i < kPaperCaseVessels; ++i) {
    const auto k = static_cast<std::size_t>(i);
    EXPECT_TRUE(run.metrics[k].converged) << kVesselNames[i];
    EXPECT_NEAR(run.metrics[k].msse_m, base.metrics[k].msse_m, 0.01) << kVesselNames[i];
    const link::ReceiverCounters& r = offset.app(i).loop().link()->receiver_counters();
    EXPECT_EQ(r.total(), r.accepted) << kVesselNames[i];
    EXPECT_EQ(offset.stats(i).failsafe_entries, 0) << kVesselNames[i];
  }
}

TEST(LockstepFaults, SpecsParseAndBadOnesAreRefused) {
  std::string error;
  const auto f = parse_fault("gnss-outage:30:2:1", error);
  ASSERT_TRUE(f) << error;
  EXPECT_EQ(f->kind, FaultKind::kGnssOutage);
  EXPECT_DOUBLE_EQ(f->start_s, 30.0);
  EXPECT_DOUBLE_EQ(f->end_s(), 32.0);
  EXPECT_EQ(f->vessel, 1);
  const auto d = parse_fault("drop:5", error);
  ASSERT_TRUE(d) << error;
  EXPECT_DOUBLE_EQ(d->percent, 5.0);
  EXPECT_EQ(d->vessel, -1);
  for (const char* bad : {"gnss-outage", "drop:0", "drop:101", "drop:5:1", "leader-outage:1:2:1", "nan:1:-2",
                          "gnss-outage:1:2:3", "fire:1:2", "drop:x"}) {
    EXPECT_FALSE(parse_fault(bad, error)) << bad;
    EXPECT_FALSE(error.empty());
  }
}

}  // namespace
}  // namespace usv::sim
