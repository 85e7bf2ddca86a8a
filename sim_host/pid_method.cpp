#include "pid_method.hpp"

#include "formation/leader_path.hpp"
#include "model/vessel_model.hpp"

namespace usv::sim {

PidMethod::PidMethod(const PidFormationGains& gains) : gains_(gains) {}

void PidMethod::reset(const Scenario& scenario) {
  scenario_ = scenario;
  first_step_ = true;
  const InputLimits limits;
  for (auto& g : generators_) g.reset();
  for (auto& t : trackers_) t.reset();
  for (auto& f : follower_refs_) f.reset();
  for (int i = 0; i < scenario.vessel_count(); ++i) {
    generators_[i].emplace(scenario.vessels[i]);
    trackers_[i].emplace(scenario.vessels[i], i == 0 ? gains_.leader : gains_.follower, limits, scenario.period_s);
  }
  for (int j = 0; j < scenario.followers; ++j) {
    FollowerReferenceSettings settings;
    settings.offset_body_m = scenario.offsets_body_m[j];
    settings.td_speed_factor_radps = scenario.td_speed_factor_radps;
    settings.td_trigger_m = scenario.td_trigger_m;
    settings.step_s = scenario.period_s;
    settings.td_hysteresis_m = gains_.heading_switch_hysteresis_m;
    settings.td_blend_m = gains_.heading_switch_blend_m;
    settings.rates_from_differentiator = gains_.slot_rates_from_differentiator;
    settings.acceleration_filter_s = gains_.slot_acceleration_filter_s;
    follower_refs_[j].emplace(settings);
    follower_refs_[j]->reset(scenario.initial_states[0][kPsi]);
  }
}

void PidMethod::step(double t_s, const std::array<State, kMaxVessels>& states,
                     const std::array<Input, kMaxVessels>& applied, std::array<VesselCommand, kMaxVessels>& out) {
  const Disturbance no_estimate = Disturbance::Zero();  // the PID has no observer
  const double h = scenario_.period_s;
  const PathKinematics leader_path = evaluate_path(scenario_.leader_path, t_s);
  const DesiredState& leader_desired =
      first_step_ ? generators_[0]->reset(leader_path, no_estimate, states[0][kPsi])
                  : generators_[0]->advance(leader_path, no_estimate, h);

  LeaderObservation leader;
  leader.state = states[0];
  leader.state_rate = vessel_dynamics(scenario_.vessels[0], states[0], applied[0], no_estimate);
  leader.distance_to_desired_m = (Eigen::Vector2d(states[0][kX], states[0][kY]) - leader_path.pos_m).norm();

  out[0].tau = trackers_[0]->step(states[0], applied[0], leader_desired);
  out[0].desired = leader_desired.chi;
  for (int j = 0; j < scenario_.followers; ++j) {
    const int i = j + 1;
    follower_refs_[j]->set_offset(scenario_.offset_at(j, t_s));
    const PathKinematics slot = follower_refs_[j]->step(leader);
    const DesiredState& desired = first_step_ ? generators_[i]->reset(slot, no_estimate, states[i][kPsi])
                                              : generators_[i]->advance(slot, no_estimate, h);
    out[i].tau = trackers_[i]->step(states[i], applied[i], desired);
    out[i].desired = desired.chi;
  }
  first_step_ = false;
}

}  // namespace usv::sim
