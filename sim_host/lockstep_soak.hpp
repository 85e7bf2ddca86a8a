#pragma once
/// The long-run soak of the lock-step harness (`usv-sim lockstep --random-faults SEED`,
/// docs/firmware.md): a random fault schedule over the whole run, and the check that every
/// fault was followed by recovery.
#include <cstdint>
#include <vector>

#include "lockstep_faults.hpp"
#include "lockstep_method.hpp"
#include "simulation.hpp"

namespace usv::sim {

struct SoakSettings {
  std::uint64_t seed = 1;
  double first_s = 30.0;         ///< the first fault starts here (after the start-up transient)
  double every_s = 60.0;         ///< one fault starts every this many seconds (>= 2 max_duration + recovery + 10)
  double min_duration_s = 2.0;   ///< each fault lasts a uniform time in [min, max]
  double max_duration_s = 10.0;
  double max_percent = 10.0;     ///< drop / corrupt / duplicate: uniform percentage in [1, max]
  /// Tracking again within this long plus the fault's duration after its end: a vessel in
  /// failsafe stops, so the ground to make up grows with the outage (docs/firmware.md, soak).
  double recovery_s = 20.0;
};

/// One fault of each period [first + k every, first + (k+1) every) that fits the run with its
/// recovery window: kind, duration, vessel and percentage drawn from the seed (mt19937_64).
std::vector<LockstepFault> random_fault_schedule(const SoakSettings& settings, double run_duration_s);

struct FaultOutcome {
  LockstepFault fault;
  /// Every vessel inside the band and reporting `tracking` from the fault's end + recovery_s +
  /// its duration until the next fault starts (or the run ends), and at least one control instant there.
  bool recovered = false;
  /// The earliest time after the fault's end from which that held (NaN when it never did).
  double recovered_after_s = 0.0;
};

/// Judges each fault of `faults` (in start order) on the run and the status history.
std::vector<FaultOutcome> fault_outcomes(const RunResult& run, const std::vector<StatusRecord>& history,
                                         const std::vector<LockstepFault>& faults, double band_m, double recovery_s);

}  // namespace usv::sim
