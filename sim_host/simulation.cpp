#include "simulation.hpp"

#include <cmath>

#include "disturbance.hpp"
#include "formation/formation_geometry.hpp"
#include "formation/leader_path.hpp"
#include "model/vessel_model.hpp"

namespace usv::sim {

namespace {
constexpr double kDivergedErrorM = 1000.0;

bool all_finite(const std::array<State, kVesselCount>& states) {
  for (const State& chi : states) {
    if (!chi.allFinite()) {
      return false;
    }
  }
  return true;
}
}  // namespace

void formation_errors(const Scenario& scenario, double t_s, const std::array<State, kVesselCount>& states,
                      std::array<Eigen::Vector2d, kVesselCount>& reference_m, std::array<double, kVesselCount>& error_m) {
  reference_m[0] = evaluate_path(scenario.leader_path, t_s).pos_m;
  const Eigen::Vector2d leader_pos(states[0][kX], states[0][kY]);
  const Eigen::Matrix2d rot = rotation(states[0][kPsi]);
  for (int j = 0; j < kFollowerCount; ++j) {
    reference_m[j + 1] = leader_pos + rot * scenario.offsets_body_m[j];
  }
  for (int i = 0; i < kVesselCount; ++i) {
    error_m[i] = (Eigen::Vector2d(states[i][kX], states[i][kY]) - reference_m[i]).norm();
  }
}

RunResult run_simulation(const Scenario& scenario, FormationMethod& method) {
  RunResult result;
  result.scenario = scenario;
  result.method = method.name();
  result.has_estimate = method.has_disturbance_estimate();
  const double h = scenario.period_s;
  const long steps = std::lround(scenario.duration_s / h);
  const int substeps = static_cast<int>(std::ceil(h / scenario.max_substep_s - 1e-9));
  const double dt = h / substeps;
  result.substeps_per_period = substeps;
  result.records.reserve(static_cast<std::size_t>(steps) + 1);

  const DisturbanceSource disturbance = disturbance_source(scenario.disturbance);
  std::array<State, kVesselCount> states = scenario.initial_states;
  std::array<Input, kVesselCount> applied;
  applied.fill(Input::Zero());
  std::array<VesselCommand, kVesselCount> commands;
  method.reset(scenario);

  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * h;
    method.step(t, states, applied, commands);
    StepRecord rec;
    rec.t_s = t;
    rec.state = states;
    rec.disturbance = disturbance.at(t);
    formation_errors(scenario, t, states, rec.metric_reference_m, rec.error_m);
    for (int i = 0; i < kVesselCount; ++i) {
      rec.desired[i] = commands[i].desired;
      rec.tau[i] = commands[i].tau;
      rec.estimate[i] = commands[i].estimate;
    }
    result.records.push_back(rec);
    bool blown_up = false;
    for (double e : rec.error_m) {
      blown_up = blown_up || !(e < kDivergedErrorM);
    }
    if (blown_up || k == steps) {
      result.diverged = blown_up;
      if (blown_up) {
        result.diverged_at_s = t;
      }
      break;
    }
    for (int i = 0; i < kVesselCount; ++i) {
      applied[i] = commands[i].tau;
    }
    for (int q = 0; q < substeps; ++q) {
      const double tq = t + q * dt;
      for (int i = 0; i < kVesselCount; ++i) {
        states[i] = rk4_step(scenario.vessel, states[i], applied[i], disturbance, tq, dt);
      }
      method.after_substep(states, applied, dt);
    }
    if (!all_finite(states)) {
      result.diverged = true;
      result.diverged_at_s = t + h;
      break;
    }
  }

  std::array<std::string, kVesselCount> names;
  for (int i = 0; i < kVesselCount; ++i) names[i] = kVesselNames[i];
  result.method_metrics_json = method.extra_metrics_json(names);
  result.extra_files = method.extra_files();

  std::vector<double> times;
  times.reserve(result.records.size());
  for (const StepRecord& rec : result.records) {
    times.push_back(rec.t_s);
  }
  for (int i = 0; i < kVesselCount; ++i) {
    std::vector<double> errors;
    errors.reserve(result.records.size());
    for (const StepRecord& rec : result.records) {
      errors.push_back(rec.error_m[i]);
    }
    result.metrics[i] = compute_metrics(times, errors, scenario.band_m);
  }
  return result;
}

}  // namespace usv::sim
