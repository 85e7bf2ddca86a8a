#pragma once
/// Three vessel applications, each on its own in-memory CAN bus with the fleet link between them
/// (separate_buses.hpp), and simulated plants, over any clock: the
/// workload of `usv-fw --bench-loop` (real clock) and of usv-bench's firmware formation cycle
/// (simulated clock). The plant is the 4-DOF model integrated with RK4 (no disturbance), its
/// sensors go out and the commands come back through the plant bus adapter (plant_bus.hpp), as in
/// lock-step and HIL; the configurations are the case 3 files of firmware/config/case3/,
/// compiled in. Nothing here comes from sim_host/.
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "firmware_config.hpp"
#include "hal/clock.hpp"
#include "model/vessel_types.hpp"
#include "plant_bus.hpp"
#include "separate_buses.hpp"
#include "vessel_app.hpp"

namespace usv::fw {

class FormationRig {
 public:
  static constexpr int kVessels = 3;
  static constexpr int kSubsteps = 10;  ///< RK4 substeps per control period

  /// Start-up (allocates): the three configurations, the buses and link, the applications, case 3's initial
  /// states. nullptr and a one-line error if a configuration does not parse.
  static std::unique_ptr<FormationRig> create(const hal::Clock& clock, std::string& error);

  /// Only create() can make the token: a rig always has its three applications.
  class Token {
    friend class FormationRig;
    Token() = default;
  };
  explicit FormationRig(Token /*token*/) {}

  /// The plant's sensor frames (and, once a second, the GNSS time) for every vessel, sent now (no heap).
  void publish_sensors();
  /// One loop cycle of vessel i at the clock's time (no heap).
  const CycleReport& step_vessel(int i, std::uint32_t overruns = 0) {
    return apps_[static_cast<std::size_t>(i)]->step(overruns);
  }
  /// Reads the force commands off the buses and holds them (no heap); returns how many arrived.
  int collect_commands();
  /// Integrates every vessel over dt_s with its held command (no heap).
  void advance_plant(double dt_s);

  double period_s() const { return period_s_; }
  const State& state(int i) const { return states_[static_cast<std::size_t>(i)]; }
  const VesselApp& app(int i) const { return *apps_[static_cast<std::size_t>(i)]; }
  const plant::SeparateBuses& buses() const { return *buses_; }

 private:
  std::unique_ptr<plant::SeparateBuses> buses_;
  std::array<FirmwareConfig, kVessels> configs_{};
  std::array<std::unique_ptr<VesselApp>, kVessels> apps_;
  std::array<State, kVessels> states_{};
  std::array<Input, kVessels> tau_{};
  double period_s_ = 0.1;
};

}  // namespace usv::fw
