#include "vessel_app.hpp"

namespace usv::fw {

std::unique_ptr<VesselApp> VesselApp::create(const FirmwareConfig& config, hal::CanBus& bus, const hal::Clock& clock,
                                             hal::FleetLink* link, const link::FleetKey* key) {
  auto app = std::make_unique<VesselApp>(Token{});
  app->loop_.emplace(config, bus, clock, link, key);
  return app;
}

const CycleReport& VesselApp::step(std::uint32_t overrun_count, bool bus_down) {
  return loop_->step(overrun_count, bus_down);
}

void VesselApp::send_zero_commands() { loop_->send_zero_commands(); }

const LoopCounters& VesselApp::counters() const { return loop_->counters(); }

const CycleReport& VesselApp::last() const { return loop_->last(); }

const SensorInputs& VesselApp::sensors() const { return loop_->sensors(); }

}  // namespace usv::fw
