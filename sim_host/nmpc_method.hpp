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

/// Np = Nc of Table 2, used by the article's variant.
inline constexpr int kArticleHorizon = 7;
/// Np = Nc of our variant (docs/mpc.md): with 0.7 s a vessel that starts pointing away from its
/// slot swings its heading in a limit cycle under the torque limits; 2 s lets it plan the turn.
inline constexpr int kOursHorizon = 20;

/// Per-vessel counters for metrics.json.
struct NmpcStats {
  long steps = 0;
  long terminal_inside = 0;
  long not_optimal = 0;
  long fallbacks = 0;
  long fallbacks_after_5s = 0;
  long iterations_total = 0;
  int iterations_max = 0;
};
/// Method 1 with horizon Np = Nc: the QIH-MPC of every vessel with the differentiator and the observer.
template <int Np>
class NmpcFormation {
 public:
  using Mpc = mpc::QihMpc<Np, Np>;

  explicit NmpcFormation(const NmpcOptions& options) : options_(options) {}
  void reset(const Scenario& scenario);
  void step(double t_s, const std::array<State, kVesselCount>& states,
            const std::array<Input, kVesselCount>& applied, std::array<VesselCommand, kVesselCount>& out);
  void after_substep(const std::array<State, kVesselCount>& states, const std::array<Input, kVesselCount>& applied,
                     double dt_s);
  std::string extra_metrics_json(const std::array<std::string, kVesselCount>& vessel_names) const;

 public:

  /// Counters of vessel i since reset().
  const NmpcStats& stats(int vessel) const { return stats_[vessel]; }

 private:

  /// Fills `ref` from the persistent generator `gen` advanced to the first sample, then copies of it.
  void build_reference(DesiredStateGenerator& gen, bool first, const std::array<PathKinematics, Np + 1>& path,
                       const Disturbance& d_hat, double heading_hint, typename Mpc::Reference& ref,
                       std::array<double, Np + 1>* yaw_accel = nullptr) const;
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
  std::array<State, Np + 2> previous_leader_states_{};
  std::array<Input, Np + 1> previous_leader_inputs_{};
  std::array<NmpcStats, kVesselCount> stats_{};
};

/// Method 1 as the simulator drives it: the horizon follows the variant.
class NmpcMethod final : public FormationMethod {
 public:
  explicit NmpcMethod(const NmpcOptions& options = {}) : options_(options) {}
  std::string name() const override { return "nmpc"; }
  bool has_disturbance_estimate() const override { return options_.use_observer; }
  void reset(const Scenario& scenario) override;
  void step(double t_s, const std::array<State, kVesselCount>& states,
            const std::array<Input, kVesselCount>& applied, std::array<VesselCommand, kVesselCount>& out) override;
  void after_substep(const std::array<State, kVesselCount>& states, const std::array<Input, kVesselCount>& applied,
                     double dt_s) override;
  std::string extra_metrics_json(const std::array<std::string, kVesselCount>& vessel_names) const override;
  /// Counters of vessel i since reset().
  const NmpcStats& stats(int vessel) const;
  /// The horizon Np = Nc chosen at reset().
  int horizon() const { return long_ ? kOursHorizon : kArticleHorizon; }

 private:
  NmpcOptions options_;
  std::optional<NmpcFormation<kArticleHorizon>> short_;
  std::optional<NmpcFormation<kOursHorizon>> long_;
};

}  // namespace usv::sim
