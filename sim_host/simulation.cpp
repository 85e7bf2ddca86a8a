#include "simulation.hpp"

#include <cmath>
#include <utility>

#include "disturbance.hpp"
#include "formation/formation_geometry.hpp"
#include "formation/leader_path.hpp"
#include "model/vessel_model.hpp"

namespace usv::sim {

namespace {
constexpr double kDivergedErrorM = 1000.0;

bool all_finite(const std::array<State, kMaxVessels>& states, int n) {
  for (int i = 0; i < n; ++i) {
    if (!states[static_cast<std::size_t>(i)].allFinite()) return false;
  }
  return true;
}

/// Vessel i's error vector Y_i - Y_id at one record in the frame of its reference (docs/metrics.md,
/// overshoot): the path's tangent for the leader, the leader's heading for a follower (the frame
/// its slot is fixed in). Same length as the earth-frame error.
Eigen::Vector2d reference_frame_error(const Scenario& scenario, const StepRecord& rec, std::size_t i) {
  const Eigen::Vector2d earth = Eigen::Vector2d(rec.state[i][kX], rec.state[i][kY]) - rec.metric_reference_m[i];
  double heading_rad = rec.state[0][kPsi];
  if (i == 0) {
    const Eigen::Vector2d v = evaluate_path(scenario.leader_path, rec.t_s).vel_mps;
    heading_rad = v.squaredNorm() > 0.0 ? std::atan2(v.y(), v.x()) : 0.0;
  }
  return rotation(heading_rad).transpose() * earth;
}
}  // namespace

void formation_errors(const Scenario& scenario, double t_s, const std::array<State, kMaxVessels>& states,
                      std::array<Eigen::Vector2d, kMaxVessels>& reference_m, std::array<double, kMaxVessels>& error_m) {
  reference_m[0] = evaluate_path(scenario.leader_path, t_s).pos_m;
  const Eigen::Vector2d leader_pos(states[0][kX], states[0][kY]);
  const Eigen::Matrix2d rot = rotation(states[0][kPsi]);
  for (int j = 0; j < scenario.followers; ++j) {
    reference_m[j + 1] = leader_pos + rot * scenario.offset_at(j, t_s);
  }
  for (int i = 0; i < scenario.vessel_count(); ++i) {
    error_m[i] = (Eigen::Vector2d(states[i][kX], states[i][kY]) - reference_m[i]).norm();
  }
}

RunRecorder::RunRecorder(const Scenario& scenario, std::string method, bool has_estimate, int substeps_per_period) {
  result_.scenario = scenario;
  result_.method = std::move(method);
  result_.has_estimate = has_estimate;
  result_.substeps_per_period = substeps_per_period;
  result_.records.reserve(static_cast<std::size_t>(std::lround(scenario.duration_s / scenario.period_s)) + 1);
}

bool RunRecorder::record(double t_s, const std::array<State, kMaxVessels>& states,
                         const std::array<State, kMaxVessels>& desired, const std::array<Input, kMaxVessels>& tau,
                         const std::array<Disturbance, kMaxVessels>& estimate, const Disturbance& disturbance) {
  StepRecord rec;
  rec.t_s = t_s;
  rec.state = states;
  rec.desired = desired;
  rec.tau = tau;
  rec.estimate = estimate;
  rec.disturbance = disturbance;
  formation_errors(result_.scenario, t_s, states, rec.metric_reference_m, rec.error_m);
  result_.records.push_back(rec);
  bool blown_up = false;
  for (double e : rec.error_m) blown_up = blown_up || !(e < kDivergedErrorM);
  if (blown_up) diverged_at(t_s);
  return blown_up;
}

void RunRecorder::diverged_at(double t_s) {
  result_.diverged = true;
  result_.diverged_at_s = t_s;
}

RunResult RunRecorder::finish(std::string method_metrics_json,
                              std::vector<std::pair<std::string, std::string>> extra_files) {
  result_.method_metrics_json = std::move(method_metrics_json);
  result_.extra_files = std::move(extra_files);
  std::vector<double> times;
  times.reserve(result_.records.size());
  for (const StepRecord& rec : result_.records) times.push_back(rec.t_s);
  std::vector<Eigen::Vector2d> errors(result_.records.size());
  for (int i = 0; i < result_.scenario.vessel_count(); ++i) {
    const auto vessel = static_cast<std::size_t>(i);
    for (std::size_t k = 0; k < result_.records.size(); ++k) {
      errors[k] = reference_frame_error(result_.scenario, result_.records[k], vessel);
    }
    result_.metrics[vessel] = compute_metrics(times, errors, result_.scenario.band_m);
  }
  result_.separation = compute_separation(result_.records, result_.scenario.vessel_count(), result_.scenario.period_s,
                                          safe_distance_m(result_.scenario));
  return std::move(result_);
}

RunResult run_simulation(const Scenario& scenario, FormationMethod& method) {
  const double h = scenario.period_s;
  const long steps = std::lround(scenario.duration_s / h);
  const int substeps = static_cast<int>(std::ceil(h / scenario.max_substep_s - 1e-9));
  const double dt = h / substeps;
  const int n = scenario.vessel_count();
  RunRecorder recorder(scenario, method.name(), method.has_disturbance_estimate(), substeps);

  const DisturbanceSource disturbance = disturbance_source(scenario.disturbance);
  std::array<State, kMaxVessels> states = scenario.initial_states;
  std::array<Input, kMaxVessels> applied;
  applied.fill(Input::Zero());
  std::array<VesselCommand, kMaxVessels> commands{};
  std::array<State, kMaxVessels> desired;
  desired.fill(State::Zero());
  std::array<Input, kMaxVessels> tau;
  tau.fill(Input::Zero());
  std::array<Disturbance, kMaxVessels> estimate;
  estimate.fill(Disturbance::Zero());
  method.reset(scenario);

  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * h;
    method.step(t, states, applied, commands);
    for (int i = 0; i < n; ++i) {
      desired[i] = commands[i].desired;
      tau[i] = commands[i].tau;
      estimate[i] = commands[i].estimate;
    }
    if (recorder.record(t, states, desired, tau, estimate, disturbance.at(t)) || k == steps) break;
    applied = tau;
    for (int q = 0; q < substeps; ++q) {
      const double tq = t + q * dt;
      for (int i = 0; i < n; ++i) {
        states[i] = rk4_step(scenario.vessels[i], states[i], applied[i], disturbance, tq, dt);
      }
      method.after_substep(states, applied, dt);
    }
    if (!all_finite(states, n)) {
      recorder.diverged_at(t + h);
      break;
    }
  }

  std::array<std::string, kMaxVessels> names;
  for (int i = 0; i < n; ++i) names[i] = kVesselNames[i];
  return recorder.finish(method.extra_metrics_json(names), method.extra_files());
}

}  // namespace usv::sim
