#pragma once
#include <array>
#include <ostream>
#include <optional>
#include <string>

#include "controller/follower_controller.hpp"
#include "controller/leader_controller.hpp"
#include "formation_method.hpp"
#include "observer/disturbance_observer.hpp"

namespace usv::sim {

/// Which choices Method 1 makes where the article's literal method fails (docs/mpc.md).
using NmpcVariant = ctl::ControllerVariant;

/// Options of Method 1.
struct NmpcOptions {
  NmpcVariant variant = NmpcVariant::kOurs;
  bool use_observer = true;
  ObserverGains observer_gains;
  std::ostream* qp_dump = nullptr;  ///< every QP solved is written here (text format, docs/qp.md)
};

using ctl::kOursObserverGainScale;

using ctl::kArticleHorizon;
using ctl::kOursHorizon;

/// Per-vessel counters for metrics.json.
struct NmpcStats {
  long steps = 0;
  long terminal_inside = 0;
  long terminal_recomputed = 0;
  long not_optimal = 0;
  long fallbacks = 0;
  long fallbacks_after_5s = 0;
  long iterations_total = 0;
  int iterations_max = 0;
};
/// Method 1 with Np prediction steps and Nc control moves: each vessel's controller (control/controller) with its observer;
/// the followers read the leader's broadcast exactly as the firmware does, without quantization.
template <int Np, int Nc = Np>
class NmpcFormation {
 public:
  explicit NmpcFormation(const NmpcOptions& options) : options_(options) {}
  void reset(const Scenario& scenario);
  void step(double t_s, const std::array<State, kVesselCount>& states,
            const std::array<Input, kVesselCount>& applied, std::array<VesselCommand, kVesselCount>& out);
  void after_substep(const std::array<State, kVesselCount>& states, const std::array<Input, kVesselCount>& applied,
                     double dt_s);
  std::string extra_metrics_json(const std::array<std::string, kVesselCount>& vessel_names) const;

  /// Counters of vessel i since reset().
  const NmpcStats& stats(int vessel) const { return stats_[vessel]; }

 private:
  template <class Mpc>
  void record(int vessel, double t_s, const Mpc& mpc, const mpc::MpcStepReport& report);

  NmpcOptions options_;
  std::optional<ctl::LeaderController<Np, Nc>> leader_;
  std::array<std::optional<ctl::FollowerController<Np, Nc>>, kFollowerCount> followers_;
  std::array<std::optional<DisturbanceObserver>, kVesselCount> observers_;
  std::array<NmpcStats, kVesselCount> stats_{};
  bool started_ = false;
  double last_step_s_ = 0.0;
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
  int horizon() const { return fine_ ? ctl::kFineHorizon : (long_ ? kOursHorizon : kArticleHorizon); }

 private:
  NmpcOptions options_;
  std::optional<NmpcFormation<kArticleHorizon>> short_;
  std::optional<NmpcFormation<kOursHorizon>> long_;
  std::optional<NmpcFormation<ctl::kFineHorizon, ctl::kFineControlHorizon>> fine_;
};

}  // namespace usv::sim
