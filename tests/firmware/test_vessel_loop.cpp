#include <gtest/gtest.h>

#include <Eigen/Core>
#include <memory>

#include "alloc_counter.hpp"
#include "can/codec.hpp"
#include "can/pgn.hpp"
#include "firmware_configs.hpp"
#include "hal/simulated_clock.hpp"
#include "model/vessel_model.hpp"
#include "plant_bus.hpp"
#include "scenario.hpp"
#include "separate_buses.hpp"
#include "vessel_app.hpp"

namespace usv::fw {
namespace {

/// Three vessel loops, each on its own in-memory bus with the fleet link between them, and the
/// plant's bus adapters, stepped by hand.
struct Bench {
  hal::SimulatedClock clock;
  std::unique_ptr<plant::SeparateBuses> buses = make_buses(clock);
  std::array<std::unique_ptr<VesselApp>, 3> apps;
  sim::Scenario scenario = *sim::paper_case(1);
  std::array<State, sim::kMaxVessels> states = scenario.initial_states;
  std::array<Input, 3> tau{};

  Bench() {
    for (int i = 0; i < 3; ++i) {
      std::string error;
      const auto config = parse_firmware_config(sim::firmware_config_text(scenario, i), "bench", error);
      apps[static_cast<std::size_t>(i)] =
          VesselApp::create(*config, buses->vessel_bus(i), buses->vessel_clock(i), &buses->vessel_link(i), &buses->key());
      buses->add_vessel(i, sim::sensor_address(i), sim::controller_address(i));
    }
  }

  /// One period: sensors out, three loop cycles, commands back, plant integrated.
  static std::unique_ptr<plant::SeparateBuses> make_buses(const hal::Clock& clock) {
    plant::SeparateBusesOptions options;
    options.origin_latitude_deg = sim::kOriginLatitudeDeg;
    options.origin_longitude_deg = sim::kOriginLongitudeDeg;
    return std::make_unique<plant::SeparateBuses>(clock, options);
  }

  void cycle() {
    buses->publish_time_if_due();
    for (int i = 0; i < 3; ++i) buses->plant(i).publish(i, states[static_cast<std::size_t>(i)]);
    for (auto& app : apps) app->step();
    plant::ReceivedFromVessel rx;
    for (int i = 0; i < 3; ++i) {
      while (buses->plant(i).receive(rx)) {
        if (rx.kind == plant::FrameKind::kCommand) tau[static_cast<std::size_t>(rx.vessel)] = rx.tau;
      }
    }
    for (int i = 0; i < 3; ++i) {
      for (int q = 0; q < 10; ++q) {
        states[static_cast<std::size_t>(i)] =
            rk4_step(scenario.vessels[static_cast<std::size_t>(i)], states[static_cast<std::size_t>(i)], tau[static_cast<std::size_t>(i)], DisturbanceSource{}, 0.0, 0.01);
      }
    }
    clock.advance_ns(100000000);
  }
};

TEST(VesselLoop, RunsWithoutHeapAllocationAfterStartUp) {
  auto bench = std::make_unique<Bench>();
  for (int k = 0; k < 20; ++k) bench->cycle();  // start-up and the first solves
  usv::test::AllocationCounter counter;
#ifdef EIGEN_RUNTIME_NO_MALLOC
  Eigen::internal::set_is_malloc_allowed(false);
#endif
  for (int k = 0; k < 1000; ++k) bench->cycle();
#ifdef EIGEN_RUNTIME_NO_MALLOC
  Eigen::internal::set_is_malloc_allowed(true);
#endif
  EXPECT_EQ(counter.allocations(), 0u);
  for (const auto& app : bench->apps) {
    EXPECT_EQ(app->last().mode, can::ControllerMode::kTracking);
    EXPECT_EQ(app->counters().failsafe_entries, 0u);
    EXPECT_EQ(app->counters().decode_errors, 0u);
  }
}

TEST(VesselLoop, ASilentSensorPutsTheVesselInFailsafeWithZeroCommandsAndItResumes) {
  auto bench = std::make_unique<Bench>();
  for (int k = 0; k < 50; ++k) bench->cycle();
  // The plant stops publishing: every vessel's sensors go stale after 0.35 s.
  for (int k = 0; k < 10; ++k) {
    for (auto& app : bench->apps) app->step();
    bench->clock.advance_ns(100000000);
  }
  for (const auto& app : bench->apps) {
    EXPECT_EQ(app->last().mode, can::ControllerMode::kFailsafe);
    EXPECT_EQ(app->last().reason, can::FailsafeReason::kPositionStale);
    EXPECT_EQ(app->last().tau, Input::Zero());
  }
  for (int k = 0; k < 30; ++k) bench->cycle();  // fresh data back longer than the 1 s hold
  for (const auto& app : bench->apps) {
    EXPECT_EQ(app->last().mode, can::ControllerMode::kTracking);
    EXPECT_EQ(app->counters().failsafe_entries, 1u);
  }
}

}  // namespace
}  // namespace usv::fw
