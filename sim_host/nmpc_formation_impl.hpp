#pragma once
/// Definitions of NmpcFormation, included by one instantiation file per horizon (compiled in
/// parallel: each instantiation of the MPC is a heavy compile).
#include "nmpc_method.hpp"

#include <cmath>
#include <algorithm>
#include <cstdio>

#include "qp_io.hpp"

namespace usv::sim {

namespace nmpc_detail {

/// The controller settings of a simulated case.
inline ctl::FormationControlSettings control_settings_of(const Scenario& scenario, NmpcVariant variant) {
  ctl::FormationControlSettings s;
  s.vessel = scenario.vessel;
  s.variant = variant;
  s.q_diagonal = scenario.q_diagonal;
  s.period_s = scenario.period_s;
  s.leader_path = scenario.leader_path;
  s.td_speed_factor_radps = scenario.td_speed_factor_radps;
  s.td_trigger_m = scenario.td_trigger_m;
  return s;
}

}  // namespace nmpc_detail

template <int Np, int Nc>
void NmpcFormation<Np, Nc>::reset(const Scenario& scenario) {
  if (options_.qp_dump != nullptr) {
    qp_io::write_qp_text_header(*options_.qp_dump);
  }
  const ctl::FormationControlSettings settings = nmpc_detail::control_settings_of(scenario, options_.variant);
  leader_.emplace(settings);
  leader_->reset(scenario.initial_states[0]);
  for (int j = 0; j < kFollowerCount; ++j) {
    followers_[j].emplace(settings, scenario.offsets_body_m[j]);
    followers_[j]->reset();
  }
  for (int i = 0; i < kVesselCount; ++i) {
    observers_[i].emplace(scenario.vessel, options_.observer_gains);
    observers_[i]->reset(scenario.initial_states[i]);
    stats_[i] = NmpcStats{};
  }
  started_ = false;
  last_step_s_ = 0.0;
}

template <int Np, int Nc>
void NmpcFormation<Np, Nc>::after_substep(const std::array<State, kVesselCount>& /*states*/,
                                      const std::array<Input, kVesselCount>& /*applied*/, double /*dt_s*/) {
  // The observer runs at the control instants only, on the measurements the vessel has there,
  // exactly as the firmware runs it (step()).
}

template <int Np, int Nc>
template <class Mpc>
void NmpcFormation<Np, Nc>::record(int vessel, double t_s, const Mpc& mpc, const mpc::MpcStepReport& report) {
  if (options_.qp_dump != nullptr) {
    *options_.qp_dump << "# t_s " << t_s << " vessel " << kVesselNames[vessel] << " status "
                      << qp::to_string(report.qp_status) << "\n";
    qp_io::write_qp_text(*options_.qp_dump, qp_io::to_record(mpc.last_problem()));
  }
  NmpcStats& st = stats_[vessel];
  ++st.steps;
  st.terminal_inside += report.terminal_inside ? 1 : 0;
  st.terminal_recomputed += report.terminal_recomputed ? 1 : 0;
  st.not_optimal += report.qp_status == qp::QpStatus::kOptimal ? 0 : 1;
  st.fallbacks += report.fallback ? 1 : 0;
  st.fallbacks_after_5s += (report.fallback && t_s > 5.0) ? 1 : 0;
  st.iterations_total += report.qp_iterations;
  st.iterations_max = std::max(st.iterations_max, report.qp_iterations);
}

template <int Np, int Nc>
void NmpcFormation<Np, Nc>::step(double t_s, const std::array<State, kVesselCount>& states,
                             const std::array<Input, kVesselCount>& applied,
                             std::array<VesselCommand, kVesselCount>& out) {
  std::array<Disturbance, kVesselCount> d_hat;
  for (int i = 0; i < kVesselCount; ++i) {
    if (started_) observers_[i]->update(states[i], applied[i], t_s - last_step_s_);
    d_hat[i] = options_.use_observer ? observers_[i]->estimate() : Disturbance::Zero();
  }
  started_ = true;
  last_step_s_ = t_s;
  const mpc::MpcStepReport leader_report = leader_->step(t_s, states[0], applied[0], d_hat[0]);
  record(0, t_s, leader_->mpc(), leader_report);
  out[0].tau = leader_report.tau;
  out[0].desired = leader_->desired();
  out[0].estimate = d_hat[0];
  for (int j = 0; j < kFollowerCount; ++j) {
    const int i = j + 1;
    ctl::FollowerController<Np, Nc>& follower = *followers_[j];
    const mpc::MpcStepReport report = follower.step(t_s, states[i], applied[i], d_hat[i], leader_->broadcast());
    record(i, t_s, follower.mpc(), report);
    out[i].tau = report.tau;
    out[i].desired = follower.desired();
    out[i].estimate = d_hat[i];
  }
}

template <int Np, int Nc>
std::string NmpcFormation<Np, Nc>::extra_metrics_json(const std::array<std::string, kVesselCount>& names) const {
  std::string terminal = ", \"terminal_region_fraction\": {";
  std::string qp = ", \"qp\": {";
  std::string recomputed = ", \"terminal_recomputed_fraction\": {";
  char buf[320];
  for (int i = 0; i < kVesselCount; ++i) {
    const NmpcStats& st = stats_[i];
    const double steps = st.steps > 0 ? static_cast<double>(st.steps) : 1.0;
    std::snprintf(buf, sizeof buf, "%s\"%s\": %.6g", i == 0 ? "" : ", ", names[i].c_str(), st.terminal_inside / steps);
    terminal += buf;
    std::snprintf(buf, sizeof buf, "%s\"%s\": %.6g", i == 0 ? "" : ", ", names[i].c_str(), st.terminal_recomputed / steps);
    recomputed += buf;
    std::snprintf(buf, sizeof buf,
                  "%s\"%s\": {\"solves\": %ld, \"not_optimal\": %ld, \"fallbacks\": %ld, \"fallbacks_after_5s\": %ld, "
                  "\"max_iterations\": %d, \"mean_iterations\": %.6g}",
                  i == 0 ? "" : ", ", names[i].c_str(), st.steps, st.not_optimal, st.fallbacks, st.fallbacks_after_5s,
                  st.iterations_max, static_cast<double>(st.iterations_total) / steps);
    qp += buf;
  }
  std::snprintf(buf, sizeof buf, ", \"variant\": \"%s\", \"observer\": %s",
                options_.variant == NmpcVariant::kOurs ? "ours" : "article", options_.use_observer ? "true" : "false");
  return terminal + "}" + recomputed + "}" + qp + "}" + buf;
}
}  // namespace usv::sim
