#pragma once
#include <array>
#include <ostream>
#include <optional>
#include <string>

#include "formation/desired_state.hpp"
#include "formation/tracking_differentiator.hpp"
#include "formation/transition_reference.hpp"
#include "formation_method.hpp"
#include "mpc/qih_mpc.hpp"
#include "observer/disturbance_observer.hpp"

namespace usv::sim {

/// Which choices Method 1 makes where the article's literal method fails (docs/mpc.md).
enum class NmpcVariant {
  kOurs,     ///< linearized at the current state, feasible transition references, leader's current prediction
  kArticle,  ///< the article's literal choices: linearized at the desired point, TD-smoothed assumed heading
};

/// Options of Method 1.
struct NmpcOptions {
  NmpcVariant variant = NmpcVariant::kOurs;
  bool use_observer = true;
  ObserverGains observer_gains;
  std::ostream* qp_dump = nullptr;  ///< every QP solved is written here (text format, docs/qp.md)
};

/// Our observer gains are this multiple of Table 2's (docs/mpc.md: the estimation error of the
/// fast surge disturbance falls 3x, leader MSSE halves; no sensor noise is simulated yet).
inline constexpr double kOursObserverGainScale = 3.0;

inline constexpr int kHorizon = 7;         ///< Np (Table 2)
inline constexpr int kControlHorizon = 7;  ///< Nc (Table 2)

/// Method 1: the QIH-MPC of every vessel with the tracking differentiator and the observer.
class NmpcMethod final : public FormationMethod {
 public:
  using Mpc = mpc::QihMpc<kHorizon, kControlHorizon>;

  explicit NmpcMethod(const NmpcOptions& options = {});
  std::string name() const override { return "nmpc"; }
  bool has_disturbance_estimate() const override { return options_.use_observer; }
  void reset(const Scenario& scenario) override;
  void step(double t_s, const std::array<State, kVesselCount>& states,
            const std::array<Input, kVesselCount>& applied, std::array<VesselCommand, kVesselCount>& out) override;
  void after_substep(const std::array<State, kVesselCount>& states, const std::array<Input, kVesselCount>& applied,
                     double dt_s) override;
  std::string extra_metrics_json(const std::array<std::string, kVesselCount>& vessel_names) const override;

 public:
  /// Per-vessel counters for metrics.json.
  struct Stats {
    long steps = 0;
    long terminal_inside = 0;
    long not_optimal = 0;
    long fallbacks = 0;
    long fallbacks_after_5s = 0;
    long iterations_total = 0;
    int iterations_max = 0;
  };
  /// Counters of vessel i since reset().
  const Stats& stats(int vessel) const { return stats_[vessel]; }

 private:

  /// Fills `ref` from the persistent generator `gen` advanced to the first sample, then copies of it.
  void build_reference(DesiredStateGenerator& gen, bool first, const std::array<PathKinematics, kHorizon + 1>& path,
                       const Disturbance& d_hat, double heading_hint, Mpc::Reference& ref,
                       std::array<double, kHorizon + 1>* yaw_accel = nullptr) const;
  void record(int vessel, double t_s, const mpc::MpcStepReport& report);

  NmpcOptions options_;
  Scenario scenario_;
  bool first_step_ = true;
  std::array<std::optional<DesiredStateGenerator>, kVesselCount> generators_;
  std::optional<DesiredStateGenerator> leader_true_generator_;
  std::array<std::optional<Mpc>, kVesselCount> controllers_;
  std::array<std::optional<DisturbanceObserver>, kVesselCount> observers_;
  std::array<TransitionReference, kVesselCount> transitions_;
  std::optional<TrackingDifferentiator> differentiator_;
  std::array<State, kHorizon + 2> previous_leader_states_{};
  std::array<Input, kHorizon + 1> previous_leader_inputs_{};
  std::array<Stats, kVesselCount> stats_{};
};

}  // namespace usv::sim
