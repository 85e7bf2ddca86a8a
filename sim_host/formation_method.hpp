#pragma once
#include <array>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hal/link_impairment.hpp"
#include "model/vessel_types.hpp"
#include "scenario.hpp"
#include "sensing.hpp"

namespace usv::sim {

/// What a method reports for one vessel at one control step.
struct VesselCommand {
  Input tau = Input::Zero();                 ///< input applied over the next period
  State desired = State::Zero();             ///< the desired state the vessel tracked at this step
  Disturbance estimate = Disturbance::Zero();///< disturbance estimate (methods with an observer)
};

/// A formation control method as the simulator drives it: all vessels, one step at a time.
class FormationMethod {
 public:
  virtual ~FormationMethod() = default;
  /// Short name used in files and on the command line ("pid", "nmpc").
  virtual std::string name() const = 0;
  /// Whether VesselCommand::estimate carries a disturbance estimate.
  virtual bool has_disturbance_estimate() const = 0;
  /// Called once before the first step.
  virtual void reset(const Scenario& scenario) = 0;
  /// One control step at time t_s with the measured states and the inputs applied until now.
  virtual void step(double t_s, const std::array<State, kMaxVessels>& states,
                    const std::array<Input, kMaxVessels>& applied, std::array<VesselCommand, kMaxVessels>& out) = 0;
  /// Called after each plant substep (observers integrate here); default: nothing.
  virtual void after_substep(const std::array<State, kMaxVessels>& /*states*/,
                             const std::array<Input, kMaxVessels>& /*applied*/, double /*dt_s*/) {}
  /// Method-specific members appended to the run's metrics.json object (", \"key\": ..." or "").
  virtual std::string extra_metrics_json(const std::array<std::string, kMaxVessels>& /*vessel_names*/) const {
    return "";
  }
  /// Method-specific files (name, content) written beside timeseries.csv; default: none.
  virtual std::vector<std::pair<std::string, std::string>> extra_files() const { return {}; }
};

/// Names accepted by make_method, in the order `usv-sim paper` runs them.
std::array<const char*, 2> available_methods();

/// Options a method may use (the PID ignores them).
struct MethodOptions {
  int nmpc_variant = 0;              ///< 0 ours, 1 the article's literal choices
  bool use_observer = true;
  /// Multiplies lambda1 and lambda2 of Table 2; unset: 3 for our variant, 1 for the article's.
  std::optional<double> observer_gain_scale;
  std::ostream* qp_dump = nullptr;   ///< every QP solved, in the text format of docs/qp.md
  /// nmpc: the fleet link (`--link SPEC`, hal::parse_link_spec); nullopt: the direct broadcast.
  std::optional<hal::LinkImpairment> link;
  std::string link_spec;
  std::uint64_t link_seed = 1;
  /// nmpc: simulated sensors and the onboard estimator (`--sensors`); nullopt: `ideal`.
  std::optional<SensingOptions> sensing;
};

/// The method called `name`, or nullptr when there is none.
std::unique_ptr<FormationMethod> make_method(const std::string& name, const MethodOptions& options = {});

}  // namespace usv::sim
