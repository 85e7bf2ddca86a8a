#include "vessel_app.hpp"

namespace usv::fw {

std::unique_ptr<VesselApp> VesselApp::create(const FirmwareConfig& config, hal::CanBus& bus,
                                             const hal::Clock& clock) {
  auto app = std::make_unique<VesselApp>(Token{});
  if (config.control.variant == ctl::ControllerVariant::kOurs) {
    app->ours_.emplace(config, bus, clock);
  } else {
    app->article_.emplace(config, bus, clock);
  }
  return app;
}

const CycleReport& VesselApp::step(std::uint32_t overrun_count, bool bus_down) {
  return ours_ ? ours_->step(overrun_count, bus_down) : article_->step(overrun_count, bus_down);
}

void VesselApp::send_zero_commands() {
  if (ours_) {
    ours_->send_zero_commands();
  } else {
    article_->send_zero_commands();
  }
}

const LoopCounters& VesselApp::counters() const { return ours_ ? ours_->counters() : article_->counters(); }

const CycleReport& VesselApp::last() const { return ours_ ? ours_->last() : article_->last(); }

const SensorInputs& VesselApp::sensors() const { return ours_ ? ours_->sensors() : article_->sensors(); }

}  // namespace usv::fw
