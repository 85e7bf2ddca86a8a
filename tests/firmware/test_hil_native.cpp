// The HIL run (sim_host/hil_runner.cpp) natively: the same run_hil that usv-sim hil drives on
// SocketCAN, here with three real vessel applications, each on its own in-memory bus and the
// in-memory fleet link between them, all on one simulated clock. The VM test (tests/hil) keeps
// real SocketCAN and UDP; this one checks the logic.
#include <gtest/gtest.h>

#include <array>
#include <memory>

#include "firmware_configs.hpp"
#include "formation_method.hpp"
#include "hil_runner.hpp"
#include "lockstep_method.hpp"
#include "nmpc_method.hpp"
#include "sensing.hpp"
#include "separate_buses.hpp"
#include "simulation.hpp"
#include "vessel_app.hpp"

namespace usv::sim {
namespace {

/// Simulated time shared by the HIL loop and the vessel applications: when the HIL loop sleeps,
/// every application cycle due before its deadline runs, in time order, as the usv-fw
/// processes would have run meanwhile. Cycles take no simulated time.
class FleetClock final : public hal::Clock {
 public:
  std::int64_t now_ns() const override { return now_ns_; }
  void sleep_until_ns(std::int64_t deadline_ns) override {
    for (;;) {
      Process* next = nullptr;
      for (Process& p : processes_) {
        if (p.app != nullptr && p.next_ns <= deadline_ns && (next == nullptr || p.next_ns < next->next_ns)) next = &p;
      }
      if (next == nullptr) break;
      if (next->next_ns > now_ns_) now_ns_ = next->next_ns;
      next->app->step();
      next->next_ns += next->period_ns;
      // A stalled process (a slow step, a late wake-up) runs its next cycle only after the stall.
      if (next->next_ns > next->stall_at_ns && next->next_ns < next->stall_at_ns + next->stall_ns) {
        next->next_ns = next->stall_at_ns + next->stall_ns;
      }
    }
    if (deadline_ns > now_ns_) now_ns_ = deadline_ns;
  }
  /// Vessel `i`'s application starts at start_ns and then cycles every period_ns.
  void add(int i, fw::VesselApp* app, std::int64_t start_ns, std::int64_t period_ns) {
    processes_[static_cast<std::size_t>(i)] = Process{app, start_ns, period_ns};
  }
  /// Vessel `i` runs no cycle in (at_ns, at_ns + stall_ns).
  void stall(int i, std::int64_t at_ns, std::int64_t stall_ns) {
    processes_[static_cast<std::size_t>(i)].stall_at_ns = at_ns;
    processes_[static_cast<std::size_t>(i)].stall_ns = stall_ns;
  }

 private:
  struct Process {
    fw::VesselApp* app = nullptr;
    std::int64_t next_ns = 0;
    std::int64_t period_ns = 0;
    std::int64_t stall_at_ns = 0;
    std::int64_t stall_ns = 0;
  };
  std::int64_t now_ns_ = 0;
  std::array<Process, kMaxVessels> processes_{};
};

/// The in-memory bus, always up.
class MemoryHilBus final : public HilBus {
 public:
  explicit MemoryHilBus(hal::CanBus& bus) : bus_(bus) {}
  hal::CanBus& frames() override { return bus_; }
  bool is_open() const override { return true; }
  bool try_reopen() override { return true; }

 private:
  hal::CanBus& bus_;
};

double mean_error_from(const RunResult& run, int vessel, double start_s) {
  double sum = 0.0;
  int n = 0;
  for (const StepRecord& r : run.records) {
    if (r.t_s + 1e-9 < start_s) continue;
    sum += r.error_m[static_cast<std::size_t>(vessel)];
    ++n;
  }
  return n > 0 ? sum / n : 1e9;
}

TEST(HilNative, ThreeVesselApplicationsHoldTheFormationThroughTheHilLoopAsOffline) {
  Scenario scenario = *paper_case(3);
  scenario.duration_s = 40.0;  // as the VM's run
  FleetClock clock;
  plant::SeparateBusesOptions bus_options;
  bus_options.vessels = kPaperCaseVessels;
  auto buses = std::make_unique<plant::SeparateBuses>(clock, bus_options);
  std::array<std::unique_ptr<fw::VesselApp>, kMaxVessels> apps;
  std::array<std::unique_ptr<MemoryHilBus>, kMaxVessels> hil_buses;
  HilBuses hil_bus_of{};
  constexpr std::int64_t kSecondNs = 1'000'000'000;
  for (int i = 0; i < kPaperCaseVessels; ++i) {
    std::string error;
    const auto config = fw::parse_firmware_config(firmware_config_text(scenario, i), "hil-native", error);
    ASSERT_TRUE(config) << error;
    apps[static_cast<std::size_t>(i)] = fw::VesselApp::create(*config, buses->vessel_bus(i), buses->vessel_clock(i),
                                                              &buses->vessel_link(i), &buses->key());
    hil_buses[static_cast<std::size_t>(i)] =
        std::make_unique<MemoryHilBus>(buses->bus_network(i).endpoint(plant::SeparateBuses::kPlantEndpoint));
    hil_bus_of[static_cast<std::size_t>(i)] = hil_buses[static_cast<std::size_t>(i)].get();
    // The VM's start order: the simulator, then the followers after 1 s, the leader after 2 s.
    clock.add(i, apps[static_cast<std::size_t>(i)].get(), i == 0 ? 2 * kSecondNs : kSecondNs + 3'000'000 * i,
              static_cast<std::int64_t>(config->control.period_s * 1e9));
  }
  HilOptions options;
  options.interface_name = "memory";
  RunResult hil;
  HilCounters counters;
  std::vector<HilTruthRow> truth;
  std::vector<StatusRecord> status;
  std::string error;
  ASSERT_TRUE(run_hil(scenario, options, hil_bus_of, clock, hil, counters, truth, status, error)) << error;

  NmpcOptions nmpc;
  nmpc.observer_gains = ctl::observer_gains_scaled(ctl::kOursObserverGainScale);
  NmpcMethod method(nmpc);
  const RunResult offline = run_simulation(scenario, method);

  ASSERT_FALSE(hil.diverged);
  const long expected = std::lround(scenario.duration_s / scenario.period_s);
  EXPECT_EQ(static_cast<long>(hil.records.size()), expected + 1);
  EXPECT_NEAR(counters.leader_wait_s, 2.0, 0.02);
  EXPECT_EQ(counters.frames_rejected, 0);
  EXPECT_EQ(counters.send_busy + counters.send_down + counters.send_errors, 0);
  // Time 0 is put 10 ms (publish_lead_s) before the leader's first cycle, which the loop learns
  // of from that cycle's status frame: the first tick is always one late, never more here.
  EXPECT_LE(counters.missed_ticks, 1);
  for (int i = 0; i < kPaperCaseVessels; ++i) {
    const HilVesselCounters& v = counters.vessels[static_cast<std::size_t>(i)];
    EXPECT_GE(v.commands_accepted, expected) << kVesselNames[i];
    EXPECT_GE(v.status_frames, expected) << kVesselNames[i];
    EXPECT_EQ(v.commands_rejected, 0) << kVesselNames[i];
    EXPECT_EQ(v.timeout_instants, 0) << kVesselNames[i];
    EXPECT_TRUE(hil.metrics[static_cast<std::size_t>(i)].converged) << kVesselNames[i];
    EXPECT_EQ(apps[static_cast<std::size_t>(i)]->counters().decode_errors, 0u) << kVesselNames[i];
    // The leader's trajectory came over the link, every datagram accepted.
    ASSERT_TRUE(apps[static_cast<std::size_t>(i)]->loop().link().has_value()) << kVesselNames[i];
    const link::ReceiverCounters& rc = apps[static_cast<std::size_t>(i)]->loop().link()->receiver_counters();
    EXPECT_GT(rc.accepted, 0u) << kVesselNames[i];
    EXPECT_EQ(rc.bad_mac + rc.replayed + rc.too_old + rc.unknown_sender + rc.malformed, 0u) << kVesselNames[i];
    // As the VM test (tests/hil/check_hil.py): the mean error over t >= 20 s against offline.
    const double diff = mean_error_from(hil, i, 20.0) - mean_error_from(offline, i, 20.0);
    EXPECT_LT(std::abs(diff), i == 0 ? 0.02 : 0.05) << kVesselNames[i];
  }
  // Every publication is in the truth file: ten fields, three vessels, 10 Hz, waiting phase too.
  EXPECT_GE(truth.size(), static_cast<std::size_t>(10 * kPaperCaseVessels * (expected + 1)));
  EXPECT_GE(status.size(), static_cast<std::size_t>(kPaperCaseVessels * expected));
}

/// Case 3 for 40 s through the HIL loop on the rtk sensors (seed 3), every application on the
/// configuration of `usv-sim firmware-config --sensors rtk --hil`, started in the VM's order.
struct RtkHil {
  Scenario scenario = *paper_case(3);
  SensingOptions sensing;
  FleetClock clock;
  std::unique_ptr<plant::SeparateBuses> buses;
  std::array<std::unique_ptr<fw::VesselApp>, kMaxVessels> apps;
  std::array<std::unique_ptr<MemoryHilBus>, kMaxVessels> hil_buses;
  RunResult hil;
  HilCounters counters;
  std::vector<HilTruthRow> truth;
  static constexpr std::int64_t kSecondNs = 1'000'000'000;
  static constexpr std::int64_t kLeaderStartNs = 2 * kSecondNs;

  RtkHil() {
    scenario.duration_s = 40.0;  // as the VM's sensors run
    sensing.name = "rtk";
    sensing.profile = *shipped_profile("rtk");
    sensing.seed = 3;
    plant::SeparateBusesOptions bus_options;
    bus_options.vessels = kPaperCaseVessels;
    buses = std::make_unique<plant::SeparateBuses>(clock, bus_options);
    for (int i = 0; i < kPaperCaseVessels; ++i) {
      std::string error;
      const auto config = fw::parse_firmware_config(hil_firmware_config_text(scenario, i, sensing), "hil-native", error);
      EXPECT_TRUE(config && config->estimator) << error;
      if (!config) return;
      apps[static_cast<std::size_t>(i)] = fw::VesselApp::create(*config, buses->vessel_bus(i), buses->vessel_clock(i),
                                                                &buses->vessel_link(i), &buses->key());
      hil_buses[static_cast<std::size_t>(i)] =
          std::make_unique<MemoryHilBus>(buses->bus_network(i).endpoint(plant::SeparateBuses::kPlantEndpoint));
      const std::int64_t start_ns = i == 0 ? kLeaderStartNs : kSecondNs + std::int64_t{3'000'000} * i;
      clock.add(i, apps[static_cast<std::size_t>(i)].get(), start_ns, static_cast<std::int64_t>(config->control.period_s * 1e9));
    }
  }

  bool run(std::string& error) {
    HilBuses hil_bus_of{};
    for (int i = 0; i < kPaperCaseVessels; ++i) hil_bus_of[static_cast<std::size_t>(i)] = hil_buses[static_cast<std::size_t>(i)].get();
    HilOptions options;
    options.interface_name = "memory";
    options.sensing = sensing;
    std::vector<StatusRecord> status;
    return run_hil(scenario, options, hil_bus_of, clock, hil, counters, truth, status, error);
  }
};

// --sensors rtk: the HIL plant publishes the simulated sensors' samples per 10 ms tick (the
// lock-step publisher), every application steers by its estimator: the offline rtk run's MSSE
// within 0.01 m (issue 20's criterion, the VM test's too), no failsafe, the standard sensor set.
TEST(HilNative, OnTheRtkSensorsEveryVesselMatchesTheOfflineRtkRunWithoutFailsafe) {
  RtkHil rig;
  std::string error;
  ASSERT_TRUE(rig.run(error)) << error;
  MethodOptions offline_options;
  offline_options.sensing = rig.sensing;
  const RunResult offline = run_simulation(rig.scenario, *make_method("nmpc", offline_options));

  ASSERT_FALSE(rig.hil.diverged);
  EXPECT_EQ(rig.counters.frames_rejected, 0);
  EXPECT_EQ(rig.counters.sensor_encode_failures, 0);
  for (int i = 0; i < kPaperCaseVessels; ++i) {
    const auto k = static_cast<std::size_t>(i);
    EXPECT_TRUE(rig.hil.metrics[k].converged) << kVesselNames[i];
    EXPECT_NEAR(rig.hil.metrics[k].msse_m, offline.metrics[k].msse_m, 0.01) << kVesselNames[i];
    EXPECT_EQ(rig.counters.vessels[k].failsafe_entries, 0) << kVesselNames[i];
    EXPECT_EQ(rig.counters.vessels[k].failsafe_status_frames, 0) << kVesselNames[i];
    const fw::VesselApp& app = *rig.apps[k];
    EXPECT_EQ(app.counters().failsafe_entries, 0u) << kVesselNames[i];
    EXPECT_EQ(app.counters().decode_errors, 0u) << kVesselNames[i];
    EXPECT_EQ(app.loop().counters().measurements_refused, 0u) << kVesselNames[i];
    const est::VesselEkf& ekf = *app.loop().controller().estimator();
    EXPECT_GT(ekf.counters(est::MeasurementKind::kPositionNorth).fused, 350u) << kVesselNames[i];
    EXPECT_EQ(ekf.counters(est::MeasurementKind::kLogSurge).fused, 0u) << kVesselNames[i];
    EXPECT_EQ(ekf.counters(est::MeasurementKind::kSpeedThroughWater).fused, 0u) << kVesselNames[i];
  }
  // The standard set on the buses: 129029 and the rest, never 130578 or 128259.
  std::size_t gnss_rows = 0;
  for (const HilTruthRow& r : rig.truth) {
    EXPECT_NE(r.pgn, 130578u);
    EXPECT_NE(r.pgn, 128259u);
    gnss_rows += r.pgn == 129029u ? 1 : 0;
  }
  EXPECT_GT(gnss_rows, static_cast<std::size_t>(2 * kPaperCaseVessels * 350));
}

// A late cycle (the VM's emulated CPU: MPC steps up to 0.5 s) is longer than the estimator's
// largest step (0.2 s). The loop advances the estimator in steps it takes, so its clock stays the
// loop's and the measurements stamped on that clock keep being fused (a refused step used to
// leave the estimator behind for good, every later measurement from its future).
TEST(HilNative, AnEstimatorKeepsItsClockThroughALateCycle) {
  RtkHil rig;
  // The leader runs no cycle for 0.45 s from 10 s into the mission.
  rig.clock.stall(0, RtkHil::kLeaderStartNs + 10 * RtkHil::kSecondNs, 450'000'000);
  std::string error;
  ASSERT_TRUE(rig.run(error)) << error;
  ASSERT_FALSE(rig.hil.diverged);
  const fw::VesselApp& leader = *rig.apps[0];
  const est::VesselEkf& ekf = *leader.loop().controller().estimator();
  EXPECT_EQ(ekf.filter_counters().steps_refused, 0u);
  // What queued up during the stall may be older than the fusion window (refused as too old);
  // nothing after it is from the estimator's future.
  std::uint32_t from_the_future = 0;
  for (int k = 0; k < est::kMeasurementKindCount; ++k) {
    from_the_future += ekf.counters(static_cast<est::MeasurementKind>(k)).refused_future;
  }
  EXPECT_EQ(from_the_future, 0u);
  EXPECT_GT(ekf.counters(est::MeasurementKind::kPositionNorth).fused, 340u);
  EXPECT_TRUE(rig.hil.metrics[0].converged);
  EXPECT_EQ(leader.loop().estimator_health().status, est::EstimatorHealth::kHealthy);
}

}  // namespace
}  // namespace usv::sim
