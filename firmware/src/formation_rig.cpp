#include "formation_rig.hpp"

#include "can/codec.hpp"
#include "can/pgn.hpp"
#include "model/vessel_model.hpp"
#include "plant_frames.hpp"
#include "rig_configs.hpp"  // generated: kRigConfigs[3], the texts of firmware/config/case3/

namespace usv::fw {

namespace {

State at_rest(double x_m, double y_m) {
  State chi = State::Zero();
  chi[kX] = x_m;
  chi[kY] = y_m;
  return chi;
}

}  // namespace

FormationRig::FormationRig(Token /*token*/, const hal::Clock& clock)
    : network_(std::make_unique<hal::MemoryCanNetwork>(clock, kVessels + 1)) {}

std::unique_ptr<FormationRig> FormationRig::create(const hal::Clock& clock, std::string& error) {
  // The clock must outlive the rig (the network and the applications read it).
  auto rig = std::make_unique<FormationRig>(Token{}, clock);
  for (int i = 0; i < kVessels; ++i) {
    const std::optional<FirmwareConfig> config =
        parse_firmware_config(kRigConfigs[i], std::string("firmware/config/case3/vessel") + std::to_string(i) + ".conf",
                              error);
    if (!config) return nullptr;
    rig->configs_[static_cast<std::size_t>(i)] = *config;
  }
  rig->period_s_ = rig->configs_[0].control.period_s;
  for (int i = 0; i < kVessels; ++i) {
    rig->apps_[static_cast<std::size_t>(i)] = VesselApp::create(
        rig->configs_[static_cast<std::size_t>(i)], rig->network_->endpoint(static_cast<std::size_t>(i) + 1), clock);
  }
  // Case 3 (docs/scenarios.md): at rest at (3, 10), (4, 14), (6, 3).
  rig->states_ = {at_rest(3.0, 10.0), at_rest(4.0, 14.0), at_rest(6.0, 3.0)};
  rig->tau_.fill(Input::Zero());
  return rig;
}

void FormationRig::publish_sensors() {
  hal::CanBus& bus = network_->endpoint(0);
  for (int i = 0; i < kVessels; ++i) {
    const FirmwareConfig& c = configs_[static_cast<std::size_t>(i)];
    SensorFrames frames{};
    int failures = 0;
    const int n = sensor_frames(states_[static_cast<std::size_t>(i)], c.can.sensors, sid_, c.origin_latitude_deg,
                                c.origin_longitude_deg, SensorSelection{}, fast_sequence_, frames, failures);
    for (int k = 0; k < n; ++k) bus.send(frames[static_cast<std::size_t>(k)]);
  }
  sid_ = static_cast<std::uint8_t>((sid_ + 1) % 250);
  fast_sequence_ = static_cast<std::uint8_t>((fast_sequence_ + 1) & 7u);
}

int FormationRig::collect_commands() {
  hal::CanBus& bus = network_->endpoint(0);
  hal::ReceivedFrame rx;
  int received = 0;
  for (std::size_t n = 0; n < hal::MemoryCanNetwork::kQueueFrames; ++n) {
    if (bus.receive(rx) != hal::CanStatus::kOk) break;
    const can::Identifier id = can::unpack_identifier(rx.frame.id);
    if (id.pgn != can::kPgnForceCommand) continue;
    for (int i = 0; i < kVessels; ++i) {
      if (id.source != configs_[static_cast<std::size_t>(i)].can.controller) continue;
      can::ForceCommand cmd;
      if (can::decode(rx.frame.data.data(), rx.frame.length, cmd) != can::CodecStatus::kOk) break;
      if (cmd.tau_u_n && cmd.tau_p_nm && cmd.tau_r_nm) {
        tau_[static_cast<std::size_t>(i)] = Input(*cmd.tau_u_n, *cmd.tau_p_nm, *cmd.tau_r_nm);
        ++received;
      }
      break;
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
