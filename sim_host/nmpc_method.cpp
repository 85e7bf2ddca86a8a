#include "nmpc_method.hpp"

#include <algorithm>
#include <cstdio>

#include "qp_io.hpp"

namespace usv::sim {

ctl::VesselControllerSettings vessel_controller_settings(const Scenario& scenario, int vessel,
                                                         const NmpcOptions& options) {
  ctl::VesselControllerSettings s;
  s.control.vessel = scenario.vessels[static_cast<std::size_t>(vessel)];
  s.control.variant = options.variant;
  s.control.q_diagonal = scenario.q_diagonal;
  s.control.period_s = scenario.period_s;
  s.control.leader_path = scenario.leader_path;
  s.control.td_speed_factor_radps = scenario.td_speed_factor_radps;
  s.control.td_trigger_m = scenario.td_trigger_m;
  s.leader = vessel == 0;
  if (vessel > 0) {
    s.offset_body_m = scenario.offsets_body_m[static_cast<std::size_t>(vessel - 1)];
    if (scenario.reconfigure) {
      s.offset_change = ctl::OffsetChange{scenario.reconfigure->at_s,
                                          scenario.reconfigure->offsets_body_m[static_cast<std::size_t>(vessel - 1)]};
    }
  }
  s.use_observer = options.use_observer;
  s.observer_gains = options.observer_gains;
  return s;
}

void NmpcMethod::reset(const Scenario& scenario) {
  if (options_.qp_dump != nullptr) qp_io::write_qp_text_header(*options_.qp_dump);
  vessel_count_ = scenario.vessel_count();
  for (auto& c : controllers_) c.reset();
  for (int i = 0; i < vessel_count_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    controllers_[k].emplace(vessel_controller_settings(scenario, i, options_));
    controllers_[k]->restart(scenario.initial_states[k]);
    stats_[k] = NmpcStats{};
  }
  last_step_s_ = 0.0;
}

ctl::Horizon NmpcMethod::horizon() const { return controllers_[0] ? controllers_[0]->horizon() : ctl::Horizon{}; }

void NmpcMethod::record(int vessel, double t_s, const ctl::VesselStep& step) {
  const mpc::MpcStepReport& report = step.mpc;
  if (options_.qp_dump != nullptr) {
    *options_.qp_dump << "# t_s " << t_s << " vessel " << kVesselNames[vessel] << " status "
                      << qp::to_string(report.qp_status) << "\n";
    controllers_[static_cast<std::size_t>(vessel)]->visit_mpc(
        [this](const auto& mpc) { qp_io::write_qp_text(*options_.qp_dump, qp_io::to_record(mpc.last_problem())); });
  }
  NmpcStats& st = stats_[static_cast<std::size_t>(vessel)];
  ++st.steps;
  st.terminal_inside += report.terminal_inside ? 1 : 0;
  st.terminal_recomputed += report.terminal_recomputed ? 1 : 0;
  st.not_optimal += report.qp_status == qp::QpStatus::kOptimal ? 0 : 1;
  st.fallbacks += report.fallback ? 1 : 0;
  st.fallbacks_after_5s += (report.fallback && t_s > 5.0) ? 1 : 0;
  st.iterations_total += report.qp_iterations;
  st.iterations_max = std::max(st.iterations_max, report.qp_iterations);
}

void NmpcMethod::step(double t_s, const std::array<State, kMaxVessels>& states,
                      const std::array<Input, kMaxVessels>& /*applied: each controller keeps its own*/,
                      std::array<VesselCommand, kMaxVessels>& out) {
  const double dt_s = t_s - last_step_s_;
  last_step_s_ = t_s;
  for (int i = 0; i < vessel_count_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    ctl::VesselController& c = *controllers_[k];
    const ctl::VesselStep& r = c.step(t_s, states[k], dt_s, i == 0 ? nullptr : &controllers_[0]->broadcast());
    record(i, t_s, r);
    out[k].tau = r.tau;
    out[k].desired = r.desired;
    out[k].estimate = r.estimate;
  }
}

std::string NmpcMethod::extra_metrics_json(const std::array<std::string, kMaxVessels>& names) const {
  std::string terminal = ", \"terminal_region_fraction\": {";
  std::string qp = ", \"qp\": {";
  std::string recomputed = ", \"terminal_recomputed_fraction\": {";
  char buf[320];
  for (int i = 0; i < vessel_count_; ++i) {
    const NmpcStats& st = stats_[static_cast<std::size_t>(i)];
    const double steps = st.steps > 0 ? static_cast<double>(st.steps) : 1.0;
    const char* name = names[static_cast<std::size_t>(i)].c_str();
    std::snprintf(buf, sizeof buf, "%s\"%s\": %.6g", i == 0 ? "" : ", ", name, st.terminal_inside / steps);
    terminal += buf;
    std::snprintf(buf, sizeof buf, "%s\"%s\": %.6g", i == 0 ? "" : ", ", name, st.terminal_recomputed / steps);
    recomputed += buf;
    std::snprintf(buf, sizeof buf,
                  "%s\"%s\": {\"solves\": %ld, \"not_optimal\": %ld, \"fallbacks\": %ld, \"fallbacks_after_5s\": %ld, "
                  "\"max_iterations\": %d, \"mean_iterations\": %.6g}",
                  i == 0 ? "" : ", ", name, st.steps, st.not_optimal, st.fallbacks, st.fallbacks_after_5s,
                  st.iterations_max, static_cast<double>(st.iterations_total) / steps);
    qp += buf;
  }
  const ctl::Horizon h = horizon();
  std::snprintf(buf, sizeof buf, ", \"variant\": \"%s\", \"observer\": %s, \"horizon\": %d, \"control_horizon\": %d",
                options_.variant == NmpcVariant::kOurs ? "ours" : "article", options_.use_observer ? "true" : "false",
                h.prediction_steps, h.control_moves);
  return terminal + "}" + recomputed + "}" + qp + "}" + buf;
}

}  // namespace usv::sim
