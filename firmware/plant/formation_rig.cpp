#include "formation_rig.hpp"

#include "model/vessel_model.hpp"
#include "rig_configs.hpp"  // generated: kRigConfigs[3], the texts of firmware/config/case3/

namespace usv::fw {

std::unique_ptr<FormationRig> FormationRig::create(const hal::Clock& clock, std::string& error) {
  // The clock must outlive the rig (the network and the applications read it).
  auto rig = std::make_unique<FormationRig>(Token{});
  for (int i = 0; i < kVessels; ++i) {
    const std::optional<FirmwareConfig> config =
        parse_firmware_config(kRigConfigs[i], std::string("firmware/config/case3/vessel") + std::to_string(i) + ".conf",
                              error);
    if (!config) return nullptr;
    rig->configs_[static_cast<std::size_t>(i)] = *config;
  }
  rig->period_s_ = rig->configs_[0].control.period_s;
  plant::SeparateBusesOptions options;
  options.vessels = kVessels;
  options.origin_latitude_deg = rig->configs_[0].origin_latitude_deg;
  options.origin_longitude_deg = rig->configs_[0].origin_longitude_deg;
  rig->buses_ = std::make_unique<plant::SeparateBuses>(clock, options);
  plant::SeparateBuses& fleet = *rig->buses_;
  for (int i = 0; i < kVessels; ++i) {
    const FirmwareConfig& c = rig->configs_[static_cast<std::size_t>(i)];
    fleet.add_vessel(i, c.can.sensors, c.can.controller);
    rig->apps_[static_cast<std::size_t>(i)] =
        VesselApp::create(c, fleet.vessel_bus(i), fleet.vessel_clock(i), &fleet.vessel_link(i), &fleet.key());
  }
  // Case 3 (docs/scenarios.md): at rest at (3, 10), (4, 14), (6, 3).
  rig->states_ = {state_at_rest(3.0, 10.0), state_at_rest(4.0, 14.0), state_at_rest(6.0, 3.0)};
  rig->tau_.fill(Input::Zero());
  return rig;
}

void FormationRig::publish_sensors() {
  buses_->publish_time_if_due();
  for (int i = 0; i < kVessels; ++i) buses_->plant(i).publish(i, states_[static_cast<std::size_t>(i)]);
}

int FormationRig::collect_commands() {
  plant::ReceivedFromVessel rx;
  int received = 0;
  // Bounded: each network queue holds at most kQueueFrames frames.
  for (int i = 0; i < kVessels; ++i) {
    for (std::size_t n = 0; n < hal::MemoryCanNetwork::kQueueFrames && buses_->plant(i).receive(rx); ++n) {
      if (rx.kind != plant::FrameKind::kCommand || rx.vessel != i) continue;
      tau_[static_cast<std::size_t>(i)] = rx.tau;
      ++received;
    }
  }
  return received;
}

void FormationRig::advance_plant(double dt_s) {
  const double dt = dt_s / kSubsteps;
  for (int i = 0; i < kVessels; ++i) {
    State& x = states_[static_cast<std::size_t>(i)];
    for (int q = 0; q < kSubsteps; ++q) {
      x = rk4_step(configs_[static_cast<std::size_t>(i)].control.vessel, x, tau_[static_cast<std::size_t>(i)],
                   DisturbanceSource{}, 0.0, dt);
    }
  }
}

}  // namespace usv::fw
