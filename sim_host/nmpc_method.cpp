#include "nmpc_method.hpp"

#include <cmath>
#include <cstdio>

#include "common/angles.hpp"
#include "formation/formation_geometry.hpp"
#include "formation/leader_path.hpp"
#include "model/vessel_model.hpp"
#include "qp_io.hpp"

namespace usv::sim {

namespace {

constexpr double kOursMaxDriftRad = 0.5;

PathKinematics motion_of(const VesselParams& params, const State& chi, const Input& tau, const Disturbance& d_hat,
                         State& chi_dot) {
  chi_dot = vessel_dynamics(params, chi, tau, d_hat);
  PathKinematics k;
  k.pos_m = Eigen::Vector2d(chi[kX], chi[kY]);
  k.vel_mps = earth_velocity_mps(chi);
  k.acc_mps2 = earth_acceleration_mps2(chi, chi_dot);
  return k;
}

}  // namespace

template <int Np>
void NmpcFormation<Np>::reset(const Scenario& scenario) {
  if (options_.qp_dump != nullptr) {
    qp_io::write_qp_text_header(*options_.qp_dump);
  }
  scenario_ = scenario;
  first_step_ = true;
  const bool ours = options_.variant == NmpcVariant::kOurs;
  DesiredStateSettings desired_settings;
  if (ours) {
    desired_settings.max_drift_rad = kOursMaxDriftRad;
  }
  mpc::MpcSettings settings;
  settings.q_diagonal = scenario.q_diagonal;
  settings.period_s = scenario.period_s;
  settings.linearization = ours ? mpc::Linearization::kCurrentState : mpc::Linearization::kDesired;
  for (int i = 0; i < kVesselCount; ++i) {
    generators_[i].emplace(scenario.vessel, desired_settings);
    controllers_[i].emplace(scenario.vessel, settings);
    observers_[i].emplace(scenario.vessel, options_.observer_gains);
    observers_[i]->reset(scenario.initial_states[i]);
    transitions_[i] = TransitionReference();
    stats_[i] = NmpcStats{};
  }
  leader_true_generator_.emplace(scenario.vessel, desired_settings);
  differentiator_.emplace(scenario.td_speed_factor_radps, scenario.period_s);
  differentiator_->reset(scenario.initial_states[0][kPsi], 0.0);
}

template <int Np>
void NmpcFormation<Np>::after_substep(const std::array<State, kVesselCount>& states,
                               const std::array<Input, kVesselCount>& applied, double dt_s) {
  for (int i = 0; i < kVesselCount; ++i) {
    observers_[i]->update(states[i], applied[i], dt_s);
  }
}

template <int Np>
void NmpcFormation<Np>::build_reference(DesiredStateGenerator& gen, bool first,
                                 const std::array<PathKinematics, Np + 1>& path, const Disturbance& d_hat,
                                 double heading_hint, typename Mpc::Reference& ref,
                                 std::array<double, Np + 1>* yaw_accel) const {
  const double h = scenario_.period_s;
  const DesiredState& now = first ? gen.reset(path[0], d_hat, heading_hint) : gen.advance(path[0], d_hat, h);
  ref.chi[0] = now.chi;
  ref.tau[0] = now.tau;
  if (yaw_accel != nullptr) (*yaw_accel)[0] = now.yaw_accel_radps2;
  DesiredStateGenerator ahead = gen;
  for (int s = 1; s <= Np; ++s) {
    const DesiredState& d = ahead.advance(path[s], d_hat, h);
    ref.chi[s] = d.chi;
    ref.tau[s] = d.tau;
    if (yaw_accel != nullptr) (*yaw_accel)[s] = d.yaw_accel_radps2;
  }
}

template <int Np>
void NmpcFormation<Np>::record(int vessel, double t_s, const mpc::MpcStepReport& report) {
  if (options_.qp_dump != nullptr) {
    *options_.qp_dump << "# t_s " << t_s << " vessel " << kVesselNames[vessel] << " status "
                      << qp::to_string(report.qp_status) << "\n";
    qp_io::write_qp_text(*options_.qp_dump, qp_io::to_record(controllers_[vessel]->last_problem()));
  }
  NmpcStats& st = stats_[vessel];
  ++st.steps;
  st.terminal_inside += report.terminal_inside ? 1 : 0;
  st.not_optimal += report.qp_status == qp::QpStatus::optimal ? 0 : 1;
  st.fallbacks += report.fallback ? 1 : 0;
  st.fallbacks_after_5s += (report.fallback && t_s > 5.0) ? 1 : 0;
  st.iterations_total += report.qp_iterations;
  st.iterations_max = std::max(st.iterations_max, report.qp_iterations);
}

template <int Np>
void NmpcFormation<Np>::step(double t_s, const std::array<State, kVesselCount>& states,
                      const std::array<Input, kVesselCount>& applied, std::array<VesselCommand, kVesselCount>& out) {
  const bool ours = options_.variant == NmpcVariant::kOurs;
  const double h = scenario_.period_s;
  const VesselParams& params = scenario_.vessel;
  std::array<Disturbance, kVesselCount> d_hat;
  for (int i = 0; i < kVesselCount; ++i) {
    d_hat[i] = options_.use_observer ? observers_[i]->estimate() : Disturbance::Zero();
  }

  // Leader: its path, through a feasible transition while it is far from it (ours).
  std::array<PathKinematics, Np + 1> true_path;
  for (int s = 0; s <= Np; ++s) true_path[s] = evaluate_path(scenario_.leader_path, t_s + s * h);
  const Eigen::Vector2d leader_pos(states[0][kX], states[0][kY]);
  const double leader_distance = (leader_pos - true_path[0].pos_m).norm();
  std::array<PathKinematics, Np + 1> leader_path = true_path;
  TransitionReference& lt = transitions_[0];
  if (ours) {
    if (!lt.active(t_s) && leader_distance > lt.settings().trigger_distance_m) {
      lt.start(t_s, leader_pos, true_path[0], true_path[0].vel_mps);
    }
    if (lt.active(t_s)) {
      for (int s = 0; s <= Np; ++s) leader_path[s] = lt.apply(t_s + s * h, true_path[s]);
    }
  }
  typename Mpc::Reference leader_ref;
  build_reference(*generators_[0], first_step_, leader_path, d_hat[0], states[0][kPsi], leader_ref);
  typename Mpc::Reference leader_true_ref;
  std::array<double, Np + 1> leader_true_yaw_accel{};
  build_reference(*leader_true_generator_, first_step_, true_path, d_hat[0], states[0][kPsi], leader_true_ref,
                  &leader_true_yaw_accel);

  const mpc::MpcStepReport leader_report = controllers_[0]->step(states[0], applied[0], leader_ref, d_hat[0]);
  record(0, t_s, leader_report);
  out[0].tau = leader_report.tau;
  out[0].desired = leader_ref.chi[0];
  out[0].estimate = d_hat[0];

  // The leader's assumed trajectory over the horizon (Eq. 5-6).
  std::array<State, Np + 1> assumed_states;
  std::array<Input, Np + 1> assumed_inputs;
  if (ours) {
    for (int s = 0; s <= Np; ++s) {
      assumed_states[s] = controllers_[0]->predicted_states()[s];
      assumed_inputs[s] = controllers_[0]->predicted_inputs()[s];
    }
  } else if (first_step_) {
    assumed_states[0] = states[0];
    for (int s = 0; s <= Np; ++s) {
      assumed_inputs[s] = leader_ref.tau[s];
      if (s < Np) {
        assumed_states[s + 1] =
            assumed_states[s] + h * vessel_dynamics(params, assumed_states[s], leader_ref.tau[s], d_hat[0]);
      }
    }
  } else {
    for (int s = 0; s <= Np; ++s) {
      assumed_states[s] = previous_leader_states_[s + 1];
      assumed_inputs[s] = previous_leader_inputs_[s < Np ? s + 1 : Np];
    }
  }
  previous_leader_states_ = controllers_[0]->predicted_states();
  previous_leader_inputs_ = controllers_[0]->predicted_inputs();

  // The heading that rotates the offsets: Eq. 7-9 (article) or the leader's desired heading
  // while it is outside the beta band (ours, paper.md section 9 point 2).
  std::array<LeaderPose, Np + 1> poses;
  TrackingDifferentiator td = *differentiator_;
  for (int s = 0; s <= Np; ++s) {
    const State& sl = assumed_states[s];
    State sl_dot;
    poses[s].motion = motion_of(params, sl, assumed_inputs[s], d_hat[0], sl_dot);
    const double raw_rate = sl[kR] * std::cos(sl[kPhi]);
    const double raw_accel = sl_dot[kR] * std::cos(sl[kPhi]) - sl[kR] * sl[kP] * std::sin(sl[kPhi]);
    const TrackingDifferentiator::Output smooth = td.step(sl[kPsi]);
    if (s == 0) *differentiator_ = td;  // carry the differentiator by one control step
    bool use_alternative = false;
    double alt_heading = 0.0, alt_rate = 0.0, alt_accel = 0.0;
    if (ours) {
      use_alternative = use_smoothed_heading(leader_distance, scenario_.td_trigger_m);
      alt_heading = unwrap_near_rad(leader_true_ref.chi[s][kPsi], sl[kPsi]);
      alt_rate = leader_true_ref.chi[s][kR];
      alt_accel = leader_true_yaw_accel[s];
    } else {
      use_alternative =
          use_smoothed_heading((poses[s].motion.pos_m - true_path[s].pos_m).norm(), scenario_.td_trigger_m);
      alt_heading = unwrap_near_rad(smooth.heading_rad, sl[kPsi]);
      alt_rate = smooth.rate_radps;
      alt_accel = smooth.accel_radps2;
    }
    poses[s].heading_rad = use_alternative ? alt_heading : sl[kPsi];
    poses[s].heading_rate_radps = use_alternative ? alt_rate : raw_rate;
    poses[s].heading_accel_radps2 = use_alternative ? alt_accel : raw_accel;
  }

  for (int j = 0; j < kFollowerCount; ++j) {
    const int i = j + 1;
    std::array<PathKinematics, Np + 1> slot;
    for (int s = 0; s <= Np; ++s) slot[s] = formation_slot(poses[s], scenario_.offsets_body_m[j]);
    const Eigen::Vector2d pos(states[i][kX], states[i][kY]);
    TransitionReference& ft = transitions_[i];
    if (ours) {
      if (!ft.active(t_s) && (pos - slot[0].pos_m).norm() > ft.settings().trigger_distance_m) {
        ft.start(t_s, pos, slot[0], true_path[0].vel_mps);
      }
      if (ft.active(t_s)) {
        for (int s = 0; s <= Np; ++s) slot[s] = ft.apply(t_s + s * h, slot[s]);
      }
    }
    typename Mpc::Reference ref;
    build_reference(*generators_[i], first_step_, slot, d_hat[i], states[i][kPsi], ref);
    const mpc::MpcStepReport report = controllers_[i]->step(states[i], applied[i], ref, d_hat[i]);
    record(i, t_s, report);
    out[i].tau = report.tau;
    out[i].desired = ref.chi[0];
    out[i].estimate = d_hat[i];
  }
  first_step_ = false;
}

template <int Np>
std::string NmpcFormation<Np>::extra_metrics_json(const std::array<std::string, kVesselCount>& names) const {
  std::string terminal = ", \"terminal_region_fraction\": {";
  std::string qp = ", \"qp\": {";
  char buf[320];
  for (int i = 0; i < kVesselCount; ++i) {
    const NmpcStats& st = stats_[i];
    const double steps = st.steps > 0 ? static_cast<double>(st.steps) : 1.0;
    std::snprintf(buf, sizeof buf, "%s\"%s\": %.6g", i == 0 ? "" : ", ", names[i].c_str(), st.terminal_inside / steps);
    terminal += buf;
    std::snprintf(buf, sizeof buf,
                  "%s\"%s\": {\"solves\": %ld, \"not_optimal\": %ld, \"fallbacks\": %ld, \"fallbacks_after_5s\": %ld, "
                  "\"max_iterations\": %d, \"mean_iterations\": %.6g}",
                  i == 0 ? "" : ", ", names[i].c_str(), st.steps, st.not_optimal, st.fallbacks, st.fallbacks_after_5s,
                  st.iterations_max, static_cast<double>(st.iterations_total) / steps);
    qp += buf;
  }
  std::snprintf(buf, sizeof buf, ", \"variant\": \"%s\", \"observer\": %s",
                options_.variant == NmpcVariant::kOurs ? "ours" : "article", options_.use_observer ? "true" : "false");
  return terminal + "}" + qp + "}" + buf;
}

template class NmpcFormation<kArticleHorizon>;
template class NmpcFormation<kOursHorizon>;

void NmpcMethod::reset(const Scenario& scenario) {
  short_.reset();
  long_.reset();
  if (options_.variant == NmpcVariant::kOurs) {
    long_.emplace(options_);
    long_->reset(scenario);
  } else {
    short_.emplace(options_);
    short_->reset(scenario);
  }
}

void NmpcMethod::step(double t_s, const std::array<State, kVesselCount>& states,
                      const std::array<Input, kVesselCount>& applied, std::array<VesselCommand, kVesselCount>& out) {
  if (long_) {
    long_->step(t_s, states, applied, out);
  } else {
    short_->step(t_s, states, applied, out);
  }
}

void NmpcMethod::after_substep(const std::array<State, kVesselCount>& states,
                               const std::array<Input, kVesselCount>& applied, double dt_s) {
  if (long_) {
    long_->after_substep(states, applied, dt_s);
  } else {
    short_->after_substep(states, applied, dt_s);
  }
}

std::string NmpcMethod::extra_metrics_json(const std::array<std::string, kVesselCount>& names) const {
  char buf[64];
  std::snprintf(buf, sizeof buf, ", \"horizon\": %d", horizon());
  return (long_ ? long_->extra_metrics_json(names) : short_->extra_metrics_json(names)) + buf;
}

const NmpcStats& NmpcMethod::stats(int vessel) const {
  return long_ ? long_->stats(vessel) : short_->stats(vessel);
}

}  // namespace usv::sim
