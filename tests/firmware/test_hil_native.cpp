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
    }
    if (deadline_ns > now_ns_) now_ns_ = deadline_ns;
  }
  /// Vessel `i`'s application starts at start_ns and then cycles every period_ns.
  void add(int i, fw::VesselApp* app, std::int64_t start_ns, std::int64_t period_ns) {
    processes_[static_cast<std::size_t>(i)] = Process{app, start_ns, period_ns};
  }

 private:
  struct Process {
    fw::VesselApp* app = nullptr;
    std::int64_t next_ns = 0;
    std::int64_t period_ns = 0;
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

// --sensors rtk: the HIL plant publishes the simulated sensors' samples per 10 ms tick (the
// lock-step publisher), every application steers by its estimator on the configuration of
// `usv-sim firmware-config --sensors rtk --hil`: the offline rtk run's MSSE within 0.01 m (issue
// 20's criterion, the VM test's too), no failsafe, the standard sensor set only.
TEST(HilNative, OnTheRtkSensorsEveryVesselMatchesTheOfflineRtkRunWithoutFailsafe) {
  Scenario scenario = *paper_case(3);
  scenario.duration_s = 40.0;  // as the VM's sensors run
  SensingOptions sensing;
  sensing.name = "rtk";
  sensing.profile = *shipped_profile("rtk");
  sensing.seed = 3;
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
    const auto config = fw::parse_firmware_config(hil_firmware_config_text(scenario, i, sensing), "hil-native", error);
    ASSERT_TRUE(config) << error;
    ASSERT_TRUE(config->estimator);
    apps[static_cast<std::size_t>(i)] = fw::VesselApp::create(*config, buses->vessel_bus(i), buses->vessel_clock(i),
                                                              &buses->vessel_link(i), &buses->key());
    hil_buses[static_cast<std::size_t>(i)] =
        std::make_unique<MemoryHilBus>(buses->bus_network(i).endpoint(plant::SeparateBuses::kPlantEndpoint));
    hil_bus_of[static_cast<std::size_t>(i)] = hil_buses[static_cast<std::size_t>(i)].get();
    clock.add(i, apps[static_cast<std::size_t>(i)].get(), i == 0 ? 2 * kSecondNs : kSecondNs + 3'000'000 * i,
              static_cast<std::int64_t>(config->control.period_s * 1e9));
  }
  HilOptions options;
  options.interface_name = "memory";
  options.sensing = sensing;
  RunResult hil;
  HilCounters counters;
  std::vector<HilTruthRow> truth;
  std::vector<StatusRecord> status;
  std::string error;
  ASSERT_TRUE(run_hil(scenario, options, hil_bus_of, clock, hil, counters, truth, status, error)) << error;

  MethodOptions offline_options;
  offline_options.sensing = sensing;
  const RunResult offline = run_simulation(scenario, *make_method("nmpc", offline_options));

  ASSERT_FALSE(hil.diverged);
  EXPECT_EQ(counters.frames_rejected, 0);
  EXPECT_EQ(counters.sensor_encode_failures, 0);
  for (int i = 0; i < kPaperCaseVessels; ++i) {
    const auto k = static_cast<std::size_t>(i);
    EXPECT_TRUE(hil.metrics[k].converged) << kVesselNames[i];
    EXPECT_NEAR(hil.metrics[k].msse_m, offline.metrics[k].msse_m, 0.01) << kVesselNames[i];
    EXPECT_EQ(counters.vessels[k].failsafe_entries, 0) << kVesselNames[i];
    EXPECT_EQ(counters.vessels[k].failsafe_status_frames, 0) << kVesselNames[i];
    EXPECT_EQ(apps[k]->counters().failsafe_entries, 0u) << kVesselNames[i];
    EXPECT_EQ(apps[k]->counters().decode_errors, 0u) << kVesselNames[i];
    EXPECT_EQ(apps[k]->loop().counters().measurements_refused, 0u) << kVesselNames[i];
    const est::VesselEkf& ekf = *apps[k]->loop().controller().estimator();
    EXPECT_GT(ekf.counters(est::MeasurementKind::kPositionNorth).fused, 350u) << kVesselNames[i];
    EXPECT_EQ(ekf.counters(est::MeasurementKind::kLogSurge).fused, 0u) << kVesselNames[i];
    EXPECT_EQ(ekf.counters(est::MeasurementKind::kSpeedThroughWater).fused, 0u) << kVesselNames[i];
  }
  // The standard set on the buses: 129029 and the rest, never 130578 or 128259.
  std::size_t gnss_rows = 0;
  for (const HilTruthRow& r : truth) {
    EXPECT_NE(r.pgn, 130578u);
    EXPECT_NE(r.pgn, 128259u);
    gnss_rows += r.pgn == 129029u ? 1 : 0;
  }
  EXPECT_GT(gnss_rows, static_cast<std::size_t>(2 * kPaperCaseVessels * 350));
}

}  // namespace
}  // namespace usv::sim
