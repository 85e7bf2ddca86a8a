#pragma once
#include <array>
#include <optional>
#include <ostream>
#include <string>

#include "controller/vessel_controller.hpp"
#include "formation_method.hpp"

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
  long terminal_inside = 0, terminal_recomputed = 0;  ///< steps inside the terminal set; DARE solved
  long not_optimal = 0, fallbacks = 0, fallbacks_after_5s = 0;
  long iterations_total = 0;
  int iterations_max = 0;
};

/// The controller settings of vessel i of a simulated case: what the firmware's configuration
/// of that vessel says (sim_host/firmware_configs.cpp writes the same values).
ctl::VesselControllerSettings vessel_controller_settings(const Scenario& scenario, int vessel,
                                                         const NmpcOptions& options);

/// Method 1: every vessel's ctl::VesselController, the one the firmware runs; the followers read
/// the leader's broadcast of the same instant, without quantization. The leader steps first.
class NmpcMethod final : public FormationMethod {
 public:
  explicit NmpcMethod(const NmpcOptions& options = {}) : options_(options) {}
  std::string name() const override { return "nmpc"; }
  bool has_disturbance_estimate() const override { return options_.use_observer; }
  void reset(const Scenario& scenario) override;
  void step(double t_s, const std::array<State, kMaxVessels>& states,
            const std::array<Input, kMaxVessels>& applied, std::array<VesselCommand, kMaxVessels>& out) override;
  std::string extra_metrics_json(const std::array<std::string, kMaxVessels>& vessel_names) const override;
  /// Counters of vessel i since reset().
  const NmpcStats& stats(int vessel) const { return stats_[static_cast<std::size_t>(vessel)]; }
  /// The horizon chosen at reset() (ctl::horizon_for).
  ctl::Horizon horizon() const;

 private:
  void record(int vessel, double t_s, const ctl::VesselStep& step);

  NmpcOptions options_;
  std::array<std::optional<ctl::VesselController>, kMaxVessels> controllers_;
  std::array<NmpcStats, kMaxVessels> stats_{};
  int vessel_count_ = 0;
  double last_step_s_ = 0.0;
};

}  // namespace usv::sim
