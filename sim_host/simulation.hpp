#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "formation_method.hpp"
#include "metrics.hpp"
#include "scenario.hpp"
#include "separation_metrics.hpp"

namespace usv::sim {

/// Everything logged at one control instant t_k = k h.
struct StepRecord {
  double t_s = 0.0;
  // Vessels 0 .. scenario.vessel_count() - 1 are set; the rest stay zero.
  std::array<State, kMaxVessels> state = filled<State, kMaxVessels>(State::Zero());
  std::array<State, kMaxVessels> desired = filled<State, kMaxVessels>(State::Zero());  ///< what each controller tracked
  std::array<Input, kMaxVessels> tau = filled<Input, kMaxVessels>(Input::Zero());  ///< applied over [t_k, t_k + h)
  Disturbance disturbance = Disturbance::Zero();     ///< true disturbance at t_k (same on every vessel)
  std::array<Disturbance, kMaxVessels> estimate = filled<Disturbance, kMaxVessels>(Disturbance::Zero());
  /// Y_id of the metrics (docs/metrics.md)
  std::array<Eigen::Vector2d, kMaxVessels> metric_reference_m = filled<Eigen::Vector2d, kMaxVessels>(Eigen::Vector2d::Zero());
  std::array<double, kMaxVessels> error_m{};        ///< |Y_i - Y_id|
};

/// A finished run.
struct RunResult {
  Scenario scenario;
  std::string method;
  bool has_estimate = false;
  std::vector<StepRecord> records;
  std::array<VesselMetrics, kMaxVessels> metrics;
  SeparationMetrics separation;          ///< the closest approach of any two vessels
  bool diverged = false;                 ///< a state became non-finite or an error exceeded 1 km
  std::optional<double> diverged_at_s;
  int substeps_per_period = 0;
  std::string method_metrics_json;       ///< FormationMethod::extra_metrics_json() at the end of the run
  std::vector<std::pair<std::string, std::string>> extra_files;  ///< FormationMethod::extra_files()
};

/// The record of one run, shared by the offline run and HIL: one row per control instant, the
/// divergence rule, the metrics at the end.
class RunRecorder {
 public:
  /// Reserves room for the scenario's control instants.
  RunRecorder(const Scenario& scenario, std::string method, bool has_estimate, int substeps_per_period);

  /// Records the control instant t_s (the formation errors computed here); true when the run
  /// has diverged (an error over 1 km or not finite): the caller stops.
  bool record(double t_s, const std::array<State, kMaxVessels>& states, const std::array<State, kMaxVessels>& desired,
              const std::array<Input, kMaxVessels>& tau, const std::array<Disturbance, kMaxVessels>& estimate,
              const Disturbance& disturbance);
  /// A plant state became non-finite between control instants.
  void diverged_at(double t_s);

  /// The finished result: metrics per vessel over the recorded errors.
  RunResult finish(std::string method_metrics_json, std::vector<std::pair<std::string, std::string>> extra_files);

 private:
  RunResult result_;
};

/// Runs `scenario` with `method`: control at period h, the plant integrated with RK4 at
/// ceil(h / max_substep) equal substeps per period, inputs held over each period.
RunResult run_simulation(const Scenario& scenario, FormationMethod& method);

/// The position error of every vessel at one instant: the leader against its path, a follower
/// against Y_l + R(psi_l) L_j built from the leader's actual pose.
void formation_errors(const Scenario& scenario, double t_s, const std::array<State, kMaxVessels>& states,
                      std::array<Eigen::Vector2d, kMaxVessels>& reference_m, std::array<double, kMaxVessels>& error_m);

}  // namespace usv::sim
