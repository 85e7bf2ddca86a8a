#pragma once
/// The vessel application: its loop, built once at start-up.
#include <cstdint>
#include <memory>
#include <optional>

#include "firmware_config.hpp"
#include "hal/can_bus.hpp"
#include "hal/clock.hpp"
#include "vessel_loop.hpp"

namespace usv::fw {

class VesselApp {
 public:
  /// Start-up only: builds the controller (sizes fixed at compile time).
  /// `link` and `key` (both or neither, outliving the application): the fleet link.
  static std::unique_ptr<VesselApp> create(const FirmwareConfig& config, hal::CanBus& bus, const hal::Clock& clock,
                                           hal::FleetLink* link = nullptr, const link::FleetKey* key = nullptr);

  /// Only create() can make the token: an application always has its controller.
  class Token {
    friend class VesselApp;
    Token() = default;
  };
  explicit VesselApp(Token /*token*/) {}

  /// One loop cycle (no heap).
  const CycleReport& step(std::uint32_t overrun_count = 0, bool bus_down = false);
  void send_zero_commands();
  const LoopCounters& counters() const;
  const CycleReport& last() const;
  const SensorInputs& sensors() const;
  const VesselLoop& loop() const { return *loop_; }
  /// The horizon the controller plans (ctl::horizon_for the configured variant and period).
  const ctl::Horizon& horizon() const { return loop_->controller().horizon(); }

 private:
  std::optional<VesselLoop> loop_;
};

}  // namespace usv::fw
