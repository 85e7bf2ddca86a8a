#pragma once
/// The lock-step harness (docs/firmware.md): the firmware's loop cycle of every vessel against the
/// simulator's plants, every vessel on its own in-memory CAN bus and the fleet link between them
/// (plant::SeparateBuses), on a simulated clock, so the whole chain plant -> sensor frames -> bus
/// -> decode -> control -> command frames -> bus -> plant, and leader -> link -> followers, runs
/// deterministically. Driven by run_simulation like any method.
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "formation_method.hpp"
#include "hal/link_impairment.hpp"
#include "hal/simulated_clock.hpp"
#include "link_attacker.hpp"
#include "lockstep_faults.hpp"
#include "plant_bus.hpp"
#include "sample_publisher.hpp"
#include "sensing.hpp"
#include "separate_buses.hpp"
#include "status_records.hpp"
#include "vessel_app.hpp"

namespace usv::sim {

struct LockstepOptions {
  std::vector<LockstepFault> faults;
  std::uint64_t seed = 1;  ///< the buses' fault and the link's random sequences
  hal::LinkImpairment link;  ///< every directed pair of the fleet link (`--link SPEC`); ideal by default
  std::string link_spec = "ideal";  ///< as given, for metrics.json
  /// Vessel computers' clocks against the truth (offset at time 0, drift): the link must not care.
  std::array<std::int64_t, kMaxVessels> clock_offset_ns{};
  std::array<double, kMaxVessels> clock_drift_ppm{};
  /// The process's heap allocation count (e.g. the counting allocator of tests/support), read
  /// around every loop cycle after the first; nullptr: not counted.
  std::uint64_t (*allocation_count)() = nullptr;
  /// Simulated sensors (`--sensors`, docs/sensing.md): every vessel's firmware runs its estimator
  /// on the standard sensor set, published sample by sample at the plant's substeps. nullopt:
  /// the exact state every cycle (129025, 127257, 127251, 130578, roll rate).
  std::optional<SensingOptions> sensing;
};

/// Per-vessel totals of a lock-step run.
struct LockstepVesselStats {
  long cycles = 0;
  long failsafe_cycles = 0;       ///< status frames in failsafe mode
  long failsafe_entries = 0;      ///< tracking -> failsafe transitions seen in the status frames
  std::array<long, can::kFailsafeReasonCount> reason_cycles{};  ///< status frames per reason
  long solves = 0, not_optimal = 0, fallbacks = 0, fallbacks_after_5s = 0, iterations_total = 0;
  int iterations_max = 0;
  long commands_received = 0;     ///< force commands the plant decoded
  long commands_missing = 0;      ///< cycles without a command: the actuator held the previous one
  long commands_rejected = 0;     ///< commands that do not decode, or with a field absent or not finite (must stay 0)
  long heap_allocations_after_start = 0;  ///< in the cycles after the first (LockstepOptions::allocation_count)
};

class LockstepMethod final : public FormationMethod {
 public:
  explicit LockstepMethod(const LockstepOptions& options = {});
  ~LockstepMethod() override;
  std::string name() const override { return "lockstep"; }
  bool has_disturbance_estimate() const override { return true; }
  void reset(const Scenario& scenario) override;
  void after_substep(const std::array<State, kMaxVessels>& states, const std::array<Input, kMaxVessels>& applied,
                     double dt_s) override;
  void step(double t_s, const std::array<State, kMaxVessels>& states,
            const std::array<Input, kMaxVessels>& applied, std::array<VesselCommand, kMaxVessels>& out) override;
  std::string extra_metrics_json(const std::array<std::string, kMaxVessels>& vessel_names) const override;
  std::vector<std::pair<std::string, std::string>> extra_files() const override;

  const std::vector<StatusRecord>& status_history() const { return history_; }
  const LockstepVesselStats& stats(int vessel) const { return stats_[static_cast<std::size_t>(vessel)]; }
  /// Frames the harness could not encode (a plant value beyond a field's range).
  long sensor_encode_failures() const;
  /// The buses and the link of the current run (after reset).
  const plant::SeparateBuses& buses() const { return *buses_; }
  const fw::VesselApp& app(int vessel) const { return *apps_[static_cast<std::size_t>(vessel)]; }

 private:
  bool active(const LockstepFault& f, double t_s, int vessel) const;
  void publish_sensors(double t_s, const std::array<State, kMaxVessels>& states);
  /// With sensors: the samples of every vessel received by t_s, on its bus (faults applied).
  void publish_samples(double t_s, const std::array<State, kMaxVessels>& states);
  void collect_plant_frames(double t_s);
  void take_plant_frame(const plant::ReceivedFromVessel& rx, double t_s);
  void add_network_faults();
  void attack(double t_s);

  LockstepOptions options_;
  Scenario scenario_;
  hal::SimulatedClock clock_;
  std::unique_ptr<plant::SeparateBuses> buses_;
  std::unique_ptr<LinkAttacker> attacker_;  ///< with a link-forge or link-replay fault
  std::array<std::unique_ptr<fw::VesselApp>, kMaxVessels> apps_;
  std::array<Input, kMaxVessels> held_tau_{};
  std::array<bool, kMaxVessels> got_command_{};
  std::array<can::ControllerMode, kMaxVessels> last_mode_{};
  std::array<LockstepVesselStats, kMaxVessels> stats_{};
  std::vector<StatusRecord> history_;
  SamplePublisher samples_;  ///< with --sensors: every vessel's sensor samples onto its bus
  double substep_base_s_ = 0.0;
  int substep_count_ = 0;
};

}  // namespace usv::sim
