#pragma once
#include <array>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "controller/vessel_controller.hpp"
#include "estimation/consistency.hpp"
#include "fleet_link_client.hpp"
#include "neighbour_set.hpp"
#include "formation_method.hpp"
#include "hal/link_impairment.hpp"
#include "hal/memory_fleet_link.hpp"
#include "hal/simulated_clock.hpp"
#include "link/fleet_key.hpp"
#include "sensing.hpp"

namespace usv::sim {

/// Which choices Method 1 makes where the article's literal method fails (docs/mpc.md).
using NmpcVariant = ctl::ControllerVariant;

/// Options of Method 1.
struct NmpcOptions {
  NmpcVariant variant = NmpcVariant::kOurs;
  bool use_observer = true;
  ObserverGains observer_gains;
  std::ostream* qp_dump = nullptr;  ///< every QP solved is written here (text format, docs/qp.md)
  /// The fleet link between the vessels (`--link SPEC`, docs/link.md): every vessel's datagrams
  /// through the in-memory link with this impairment and the firmware's end of it
  /// (fleet::FleetLinkClient: authenticated, aged, degraded, failsafe). nullopt: the followers
  /// read the leader's broadcast of the same instant directly, unquantized (the article's tables).
  std::optional<hal::LinkImpairment> link;
  std::uint64_t link_seed = 1;
  std::string link_spec = "ideal";  ///< as given, for metrics.json
  ctl::LeaderLinkSettings leader_link;  ///< the firmware configurations' link.degraded/failsafe_after_s
  /// Simulated sensors and the onboard estimator (`--sensors PROFILE`, docs/sensing.md): every
  /// vessel steers by its estimator's state. nullopt: by the exact state (`ideal`, the article's).
  std::optional<SensingOptions> sensing;
  /// Benchmarks: called with (vessel, true) before and (vessel, false) after one vessel's whole
  /// control step (its frames decoded into the estimator, the estimator, observer and MPC), so
  /// that callgrind counts that alone (usv-bench-driver --what vessel). nullptr: none.
  void (*vessel_step_hook)(int vessel, bool before) = nullptr;
};

/// Per-vessel figures of the estimator against the truth, for metrics.json.
struct EstimationStats {
  long steps = 0;                    ///< control steps with an initialized estimate
  std::array<double, kStateDim> squared_error_sum{};  ///< of state() - truth, psi wrapped
  long failsafe_steps = 0;           ///< steps with an estimate not usable: zero command
  long failsafe_entries = 0;
  long failsafe_steps_in_run = 0;    ///< the same, after the first usable estimate
  double first_failsafe_s = -1.0;    ///< first entry after the first usable estimate (-1: none)
  long dead_reckoning_steps = 0;
  double outage_end_position_error_m = -1.0;  ///< |position error| at the GNSS outage's end
  double outage_max_position_sigma_m = 0.0;   ///< largest position 1-sigma during the outage
  double outage_end_position_sigma_m = -1.0;
  /// NEES of the horizon estimate against the truth at its time, every control step from
  /// kNeesFromS (the filter's start-up excluded), in step order.
  std::vector<double> nees;
  /// Over the same samples: the sum of e_i^2 / P_ii per estimated state (which states the filter
  /// is too sure or too unsure of).
  std::array<double, est::kEstimatedDim> normalized_squared_error_sum{};
};

/// The first time (s) whose NEES is recorded: the filter has converged from its first fixes.
inline constexpr double kNeesFromS = 10.0;

using ctl::kOursObserverGainScale;

using ctl::kArticleHorizon;
using ctl::kOursHorizon;

/// Per-vessel counters for metrics.json.
struct NmpcStats {
  long steps = 0;
  long terminal_inside = 0, terminal_recomputed = 0;  ///< steps inside the terminal set; DARE solved
  long model_held = 0;                                 ///< steps that held the prediction model (and H)
  long not_optimal = 0, fallbacks = 0, fallbacks_after_5s = 0;
  long iterations_total = 0;
  int iterations_max = 0;
  long held_course_steps = 0;  ///< followers, with a link: degraded, holding course
  long stopped_steps = 0;      ///< followers, with a link: failsafe (no usable trajectory), zero command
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
  void after_substep(const std::array<State, kMaxVessels>& states, const std::array<Input, kMaxVessels>& applied,
                     double dt_s) override;
  /// Counters of vessel i since reset().
  const NmpcStats& stats(int vessel) const { return stats_[static_cast<std::size_t>(vessel)]; }
  /// The horizon chosen at reset() (ctl::horizon_for).
  ctl::Horizon horizon() const;
  /// With a link: vessel i's end of it and the network (after reset()).
  const fleet::FleetLinkClient* link_client(int vessel) const {
    return clients_[static_cast<std::size_t>(vessel)] ? &*clients_[static_cast<std::size_t>(vessel)] : nullptr;
  }
  const hal::MemoryLinkNetwork* link_network() const { return network_.get(); }
  /// With sensors: vessel i's estimator figures and its sensors (after reset()).
  const EstimationStats& estimation_stats(int vessel) const { return estimation_[static_cast<std::size_t>(vessel)]; }
  const VesselSensing* sensing(int vessel) const { return sensing_[static_cast<std::size_t>(vessel)].get(); }
  const ctl::VesselController& controller(int vessel) const { return *controllers_[static_cast<std::size_t>(vessel)]; }

 private:
  void record(int vessel, double t_s, const ctl::VesselStep& step);
  void reset_link(const Scenario& scenario);
  /// The leader's step at GNSS time now_ns (its mission time is the simulation's).
  const ctl::VesselStep& leader_step_on_link(std::int64_t now_ns, const State& chi, double dt_s);
  /// A follower's step through the link at GNSS time now_ns (its mission time is the leader's,
  /// from the trajectory it holds).
  const ctl::VesselStep& follower_step_on_link(int vessel, std::int64_t now_ns, const State& chi, double dt_s);

  /// With sensors: delivers vessel i's measurements, advances its estimator and returns the state
  /// it steers by, or nullptr when the estimate is not usable (the failsafe: zero command).
  const State* estimated_state(int vessel, double t_s, double dt_s, const State& truth);
  /// Appends vessel i's NEES at the horizon when the truth of its time is kept, then keeps the
  /// truth of t_s (after the estimator's advance of this step).
  void record_nees(int vessel, double t_s, const State& truth);
  std::string estimation_metrics_json(const std::array<std::string, kMaxVessels>& names) const;

  NmpcOptions options_;
  std::array<std::unique_ptr<VesselSensing>, kMaxVessels> sensing_;
  std::array<EstimationStats, kMaxVessels> estimation_{};
  /// The truth of the 10 estimated states at the last control step, for the NEES at the next
  /// one, when the fusion horizon has reached that time.
  struct EstimatedTruth {
    double t_s = -1.0;
    est::EstimatedVector truth = est::EstimatedVector::Zero();
  };
  std::array<EstimatedTruth, kMaxVessels> last_truth_{};
  std::array<bool, kMaxVessels> tracking_{};
  std::array<bool, kMaxVessels> ever_tracked_{};
  double substep_base_s_ = 0.0;
  int substep_count_ = 0;
  // On the heap, made at reset(): with its QPs with separation rows a controller is 1.6 MB, and a
  // method object often lives on a stack (tests, benchmarks).
  std::array<std::unique_ptr<ctl::VesselController>, kMaxVessels> controllers_;
  std::array<NmpcStats, kMaxVessels> stats_{};
  int vessel_count_ = 0;
  double last_step_s_ = 0.0;
  // The link (options_.link): its clock, network, key, every vessel's end.
  hal::SimulatedClock link_clock_;
  std::unique_ptr<hal::MemoryLinkNetwork> network_;
  std::unique_ptr<link::FleetKey> key_;
  std::array<std::optional<fleet::FleetLinkClient>, kMaxVessels> clients_;
  std::array<fleet::FollowerAction, kMaxVessels> last_action_{};
  ctl::VesselStep stopped_{};
  // Without a link: every vessel's latest beacon, unquantized, as a link without delay delivers
  // them (docs/separation.md, "Wiring"); with one, each vessel's client holds what reached it.
  std::array<fleet::NeighbourBeacon, link::kMaxVessels> beacons_{};
  mpc::NeighbourSet neighbours_{};
  /// The neighbours of vessel i at GNSS time now_ns, from the beacons it has.
  const mpc::NeighbourSet* neighbours_of(int vessel, std::int64_t now_ns);
};

}  // namespace usv::sim
