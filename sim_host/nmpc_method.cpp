#include "nmpc_method.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/angles.hpp"

#include "link_metrics.hpp"
#include "qp_io.hpp"
#include "separate_buses.hpp"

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
  s.control.separation_m = scenario.separation_m;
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
  if (options.sensing) s.estimator = ekf_settings_for(options.sensing->profile, scenario.period_s);
  return s;
}

void NmpcMethod::reset(const Scenario& scenario) {
  if (options_.qp_dump != nullptr) qp_io::write_qp_text_header(*options_.qp_dump);
  vessel_count_ = scenario.vessel_count();
  for (auto& c : controllers_) c.reset();
  for (int i = 0; i < vessel_count_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    controllers_[k] = std::make_unique<ctl::VesselController>(vessel_controller_settings(scenario, i, options_));
    stats_[k] = NmpcStats{};
    estimation_[k] = EstimationStats{};
    last_truth_[k] = EstimatedTruth{};
    sensing_[k].reset();
    tracking_[k] = false;
    ever_tracked_[k] = false;
    if (options_.sensing) {
      // The vessel knows nothing until its estimator has fused its first fixes.
      sensing_[k] = std::make_unique<VesselSensing>(*options_.sensing, i);
      controllers_[k]->start_estimator(0.0);
      sensing_[k]->observe(0.0, scenario.initial_states[k]);
    } else {
      controllers_[k]->restart(scenario.initial_states[k]);
    }
  }
  substep_base_s_ = 0.0;
  substep_count_ = 0;
  last_step_s_ = 0.0;
  beacons_ = {};
  reset_link(scenario);
}

const mpc::NeighbourSet* NmpcMethod::neighbours_of(int vessel, std::int64_t now_ns) {
  const auto k = static_cast<std::size_t>(vessel);
  fleet::neighbours_from_beacons(clients_[k] ? clients_[k]->neighbours() : beacons_, vessel_count_,
                                 static_cast<std::uint8_t>(vessel), 0, now_ns, neighbours_);
  return &neighbours_;
}

void NmpcMethod::reset_link(const Scenario& scenario) {
  for (auto& c : clients_) c.reset();
  network_.reset();
  if (!options_.link) return;
  link_clock_.set_ns(0);
  network_ = std::make_unique<hal::MemoryLinkNetwork>(link_clock_, static_cast<std::size_t>(vessel_count_),
                                                      options_.link_seed);
  network_->set_impairment_all(*options_.link);
  key_ = std::make_unique<link::FleetKey>();
  plant::simulation_fleet_key(options_.link_seed, *key_);
  for (int i = 0; i < vessel_count_; ++i) {
    fleet::FleetLinkSettings s;
    s.fleet_id = 1;
    s.own_id = static_cast<std::uint8_t>(i);
    s.leader_id = 0;
    s.vessel_count = static_cast<std::uint8_t>(vessel_count_);
    s.period_s = scenario.period_s;
    s.leader = options_.leader_link;
    clients_[static_cast<std::size_t>(i)].emplace(network_->endpoint(static_cast<std::size_t>(i)), *key_, s,
                                                  link::sequence_start_from_gnss(plant::kGnssEpochNs));
    last_action_[static_cast<std::size_t>(i)] = fleet::FollowerAction::kTrack;
  }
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
  st.model_held += report.model_held ? 1 : 0;
  st.not_optimal += report.qp_status == qp::QpStatus::kOptimal ? 0 : 1;
  st.fallbacks += report.fallback ? 1 : 0;
  st.fallbacks_after_5s += (report.fallback && t_s > 5.0) ? 1 : 0;
  st.iterations_total += report.qp_iterations;
  st.iterations_max = std::max(st.iterations_max, report.qp_iterations);
}

void NmpcMethod::after_substep(const std::array<State, kMaxVessels>& states,
                               const std::array<Input, kMaxVessels>& /*applied*/, double dt_s) {
  if (!options_.sensing) return;
  ++substep_count_;
  const double t_s = substep_base_s_ + substep_count_ * dt_s;
  for (int i = 0; i < vessel_count_; ++i) sensing_[static_cast<std::size_t>(i)]->observe(t_s, states[static_cast<std::size_t>(i)]);
}

const State* NmpcMethod::estimated_state(int vessel, double t_s, double dt_s, const State& truth) {
  const auto k = static_cast<std::size_t>(vessel);
  ctl::VesselController& c = *controllers_[k];
  sensing_[k]->decode_into(c);
  const est::EstimatorHealthReport health = dt_s > 0.0 ? c.advance_estimator(dt_s) : c.estimator()->health();
  EstimationStats& st = estimation_[k];
  const est::VesselEkf& ekf = *c.estimator();
  if (ekf.initialized()) {
    ++st.steps;
    State e = ekf.state() - truth;
    e[kPsi] = wrap_angle_rad(e[kPsi]);
    for (int j = 0; j < kStateDim; ++j) st.squared_error_sum[static_cast<std::size_t>(j)] += e[j] * e[j];
  }
  record_nees(vessel, t_s, truth);
  st.dead_reckoning_steps += health.dead_reckoning ? 1 : 0;
  const SensingOptions& sensing = *options_.sensing;
  if (sensing.has_outage() && t_s >= sensing.gnss_outage_start_s && t_s < sensing.gnss_outage_end_s + 1e-9) {
    st.outage_max_position_sigma_m = std::max(st.outage_max_position_sigma_m, health.position_sigma_m);
  }
  if (sensing.has_outage() && st.outage_end_position_error_m < 0.0 && t_s >= sensing.gnss_outage_end_s - 1e-9) {
    // The first step at or after the fixes return: the dead reckoning's error, before any fix is fused.
    st.outage_end_position_error_m = std::hypot(ekf.state()[kX] - truth[kX], ekf.state()[kY] - truth[kY]);
    st.outage_end_position_sigma_m = health.position_sigma_m;
  }
  if (!health.usable()) {
    ++st.failsafe_steps;
    if (tracking_[k]) {
      ++st.failsafe_entries;
      if (st.first_failsafe_s < 0.0) st.first_failsafe_s = t_s;
    }
    if (ever_tracked_[k]) ++st.failsafe_steps_in_run;
    tracking_[k] = false;
    return nullptr;
  }
  if (!tracking_[k]) c.restart(ekf.state());
  tracking_[k] = true;
  ever_tracked_[k] = true;
  return &ekf.state();
}

void NmpcMethod::record_nees(int vessel, double t_s, const State& truth) {
  const auto k = static_cast<std::size_t>(vessel);
  const est::VesselEkf& ekf = *controllers_[k]->estimator();
  EstimatedTruth& last = last_truth_[k];
  // The horizon lags the present by the fusion delay, one control period here: the truth at the
  // previous step is the truth at the horizon.
  if (ekf.initialized() && last.t_s >= kNeesFromS && std::abs(ekf.horizon_time_s() - last.t_s) < 1e-6) {
    EstimationStats& st = estimation_[k];
    st.nees.push_back(est::estimated_states_nees(ekf.horizon_state(), ekf.horizon_covariance(), last.truth));
    est::EstimatedVector e = ekf.horizon_state().head<est::kEstimatedDim>() - last.truth;
    e[kPsi] = wrap_angle_rad(e[kPsi]);
    for (int j = 0; j < est::kEstimatedDim; ++j) {
      st.normalized_squared_error_sum[static_cast<std::size_t>(j)] += e[j] * e[j] / ekf.horizon_covariance()(j, j);
    }
  }
  last.t_s = t_s;
  last.truth.head<kStateDim>() = truth;
  last.truth.tail<2>() = sensing_[k]->model().gyro_bias_radps();
}

void NmpcMethod::step(double t_s, const std::array<State, kMaxVessels>& states,
                      const std::array<Input, kMaxVessels>& /*applied: each controller keeps its own*/,
                      std::array<VesselCommand, kMaxVessels>& out) {
  const double dt_s = t_s - last_step_s_;
  last_step_s_ = t_s;
  substep_base_s_ = t_s;
  substep_count_ = 0;
  const std::int64_t t_ns = static_cast<std::int64_t>(std::llround(t_s * 1e9));
  const std::int64_t now_ns = plant::kGnssEpochNs + t_ns;
  if (network_) link_clock_.set_ns(t_ns);
  for (int i = 0; i < vessel_count_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    ctl::VesselController& c = *controllers_[k];
    if (options_.sensing) sensing_[k]->collect(t_s);
    if (options_.vessel_step_hook != nullptr) options_.vessel_step_hook(i, true);
    const State* measured = options_.sensing ? estimated_state(i, t_s, dt_s, states[k]) : &states[k];
    if (measured == nullptr) {
      if (options_.vessel_step_hook != nullptr) options_.vessel_step_hook(i, false);
      // No usable estimate: the failsafe's zero command; nothing is sent on the link.
      if (network_) clients_[k]->receive(now_ns);
      out[k].tau = Input::Zero();
      out[k].desired = states[k];
      out[k].estimate = Disturbance::Zero();
      continue;
    }
    const State& chi = *measured;
    const ctl::VesselStep& r =
        !network_ ? c.step(t_s, chi, dt_s, i == 0 ? nullptr : &controllers_[0]->broadcast(), neighbours_of(i, now_ns))
        : i == 0  ? leader_step_on_link(now_ns, chi, dt_s)
                  : follower_step_on_link(i, now_ns, chi, dt_s);
    if (options_.vessel_step_hook != nullptr) options_.vessel_step_hook(i, false);
    if (network_) {
      fleet::FleetLinkClient& client = *clients_[k];
      if (i == 0) client.send_trajectory(c.broadcast(), now_ns);
      const bool planned = i == 0 || last_action_[k] == fleet::FollowerAction::kTrack;
      client.send_beacon(fleet::state_beacon(chi, planned ? link::VesselMode::kTracking
                                                        : last_action_[k] == fleet::FollowerAction::kHoldCourse
                                                            ? link::VesselMode::kDegraded
                                                            : link::VesselMode::kFailsafe,
                                             planned ? &c.predicted_path() : nullptr),
                         now_ns);
    }
    if (!network_) {
      // As through an ideal link: the vessels after this one in the order see this instant's
      // beacon, those before it see it at the next instant (one period old); quantized as carried.
      beacons_[k] = fleet::NeighbourBeacon{
          true, now_ns, fleet::as_carried(fleet::state_beacon(chi, link::VesselMode::kTracking, &c.predicted_path()))};
    }
    if (&r == &stopped_) {
      out[k].tau = Input::Zero();
      out[k].desired = states[k];
      out[k].estimate = Disturbance::Zero();
      continue;
    }
    record(i, t_s, r);
    out[k].tau = r.tau;
    out[k].desired = r.desired;
    out[k].estimate = r.estimate;
  }
}

const ctl::VesselStep& NmpcMethod::leader_step_on_link(std::int64_t now_ns, const State& chi, double dt_s) {
  // The leader drains the link as every vessel does (the beacons of its followers).
  clients_[0]->receive(now_ns);
  return controllers_[0]->step(last_step_s_, chi, dt_s, nullptr, neighbours_of(0, now_ns));
}

const ctl::VesselStep& NmpcMethod::follower_step_on_link(int vessel, std::int64_t now_ns, const State& chi,
                                                          double dt_s) {
  const auto k = static_cast<std::size_t>(vessel);
  fleet::FleetLinkClient& client = *clients_[k];
  ctl::VesselController& c = *controllers_[k];
  client.receive(now_ns);
  const fleet::FollowerAction action = fleet::follower_action(client.leader_state(now_ns));
  // As the firmware: tracking restarts the controller after a failsafe (FailsafeMonitor).
  const bool restart = action != fleet::FollowerAction::kStop && last_action_[k] == fleet::FollowerAction::kStop;
  last_action_[k] = action;
  NmpcStats& st = stats_[k];
  switch (action) {
    case fleet::FollowerAction::kStop:
      ++st.stopped_steps;
      return stopped_;
    case fleet::FollowerAction::kHoldCourse:
      if (restart) c.restart(chi);
      ++st.held_course_steps;
      return c.hold(chi, dt_s);
    case fleet::FollowerAction::kTrack:
    default:
      if (restart) c.restart(chi);
      return c.step(client.mission_time_s(now_ns), chi, dt_s, &client.trajectory(), neighbours_of(vessel, now_ns));
  }
}

std::string NmpcMethod::extra_metrics_json(const std::array<std::string, kMaxVessels>& names) const {
  std::string terminal = ", \"terminal_region_fraction\": {";
  std::string qp = ", \"qp\": {";
  std::string recomputed = ", \"terminal_recomputed_fraction\": {";
  std::string held = ", \"model_held_fraction\": {";
  char buf[320];
  for (int i = 0; i < vessel_count_; ++i) {
    const NmpcStats& st = stats_[static_cast<std::size_t>(i)];
    const double steps = st.steps > 0 ? static_cast<double>(st.steps) : 1.0;
    const char* name = names[static_cast<std::size_t>(i)].c_str();
    std::snprintf(buf, sizeof buf, "%s\"%s\": %.6g", i == 0 ? "" : ", ", name, st.terminal_inside / steps);
    terminal += buf;
    std::snprintf(buf, sizeof buf, "%s\"%s\": %.6g", i == 0 ? "" : ", ", name, st.terminal_recomputed / steps);
    recomputed += buf;
    std::snprintf(buf, sizeof buf, "%s\"%s\": %.6g", i == 0 ? "" : ", ", name, st.model_held / steps);
    held += buf;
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
  const std::string settings = buf;
  std::string link;
  if (network_) {
    std::array<const fleet::FleetLinkClient*, kMaxVessels> clients{};
    for (int i = 0; i < vessel_count_; ++i) clients[static_cast<std::size_t>(i)] = link_client(i);
    link = link_metrics_json(clients, vessel_count_, names, *network_, options_.link_spec);
    std::string follow = ", \"link_followers\": {";
    for (int i = 1; i < vessel_count_; ++i) {
      const NmpcStats& st = stats_[static_cast<std::size_t>(i)];
      std::snprintf(buf, sizeof buf, "%s\"%s\": {\"held_course_steps\": %ld, \"stopped_steps\": %ld}", i == 1 ? "" : ", ",
                    names[static_cast<std::size_t>(i)].c_str(), st.held_course_steps, st.stopped_steps);
      follow += buf;
    }
    link += follow + "}";
  }
  return terminal + "}" + recomputed + "}" + held + "}" + qp + "}" + settings + link + estimation_metrics_json(names);
}

std::string NmpcMethod::estimation_metrics_json(const std::array<std::string, kMaxVessels>& names) const {
  if (!options_.sensing) return ", \"sensors\": \"ideal\"";
  static constexpr std::array<const char*, kStateDim> kStateNames = {"x_m", "y_m", "phi_rad", "psi_rad",
                                                                     "u_mps", "v_mps", "p_radps", "r_radps"};
  char buf[512];
  std::string json = ", \"sensors\": \"" + options_.sensing->name + "\", \"sensor_seed\": " +
                     std::to_string(options_.sensing->seed) + ", \"estimation\": {";
  for (int i = 0; i < vessel_count_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const EstimationStats& st = estimation_[k];
    const est::VesselEkf& ekf = *controllers_[k]->estimator();
    json += std::string(i == 0 ? "" : ", ") + "\"" + names[k] + "\": {\"rms_error\": {";
    for (int j = 0; j < kStateDim; ++j) {
      const double rms = st.steps > 0 ? std::sqrt(st.squared_error_sum[static_cast<std::size_t>(j)] / st.steps) : 0.0;
      std::snprintf(buf, sizeof buf, "%s\"%s\": %.6g", j == 0 ? "" : ", ", kStateNames[static_cast<std::size_t>(j)], rms);
      json += buf;
    }
    const VesselSensing& s = *sensing_[k];
    std::snprintf(buf, sizeof buf,
                  "}, \"failsafe_steps\": %ld, \"failsafe_entries\": %ld, \"failsafe_steps_after_start\": %ld, "
                  "\"first_failsafe_s\": %.6g, \"dead_reckoning_steps\": %ld, \"frames\": %u, "
                  "\"samples_dropped\": %u, \"decode_errors\": %u",
                  st.failsafe_steps, st.failsafe_entries, st.failsafe_steps_in_run, st.first_failsafe_s,
                  st.dead_reckoning_steps, s.frames(), s.model().samples_dropped(), s.decode_errors());
    json += buf;
    double nees_sum = 0.0;
    for (double x : st.nees) nees_sum += x;
    const double samples = static_cast<double>(std::max<std::size_t>(st.nees.size(), 1));
    std::snprintf(buf, sizeof buf, ", \"nees_mean\": %.6g, \"nees_samples\": %zu, \"mean_squared_error_over_variance\": {",
                  nees_sum / samples, st.nees.size());
    json += buf;
    static constexpr std::array<const char*, est::kEstimatedDim> kEstimatedNames = {
        "x", "y", "phi", "psi", "u", "v", "p", "r", "gyro_bias_p", "gyro_bias_r"};
    for (int j = 0; j < est::kEstimatedDim; ++j) {
      std::snprintf(buf, sizeof buf, "%s\"%s\": %.4g", j == 0 ? "" : ", ", kEstimatedNames[static_cast<std::size_t>(j)],
                    st.normalized_squared_error_sum[static_cast<std::size_t>(j)] / samples);
      json += buf;
    }
    json += "}";
    if (options_.sensing->has_outage()) {
      std::snprintf(buf, sizeof buf,
                    ", \"outage_end_position_error_m\": %.6g, \"outage_end_position_sigma_m\": %.6g, "
                    "\"outage_max_position_sigma_m\": %.6g",
                    st.outage_end_position_error_m, st.outage_end_position_sigma_m, st.outage_max_position_sigma_m);
      json += buf;
    }
    json += ", " + estimator_counters_json(ekf) + "}";
  }
  return json + "}";
}

}  // namespace usv::sim
