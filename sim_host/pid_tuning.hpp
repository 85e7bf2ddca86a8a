#pragma once
#include <cstdint>
#include <string>

#include "pid/pid_gains.hpp"

namespace usv::sim {

/// Settings of the PID gain search (docs/pid.md).
struct PidTuningSettings {
  int iterations = 400;
  std::uint64_t seed = 1;
  double period_s = 0.1;
};

/// Result of the search: the best gains and their objective.
struct PidTuningResult {
  PidGains gains;
  double objective = 0.0;
  int evaluations = 0;
};

/// The objective the search minimizes over the article's three cases and all vessels:
/// sum over vessels of 5 MSSE (m) + RMSE (m) + 0.02 convergence time (s), a never-converged
/// vessel counted as converging 100 s after the end of its run, and a diverged run as 1e6.
double pid_objective(const PidGains& gains, double period_s);

/// A (1+1) evolution strategy in the logarithm of every gain, from `start`, step size adapted
/// by the one-fifth rule; deterministic for a given seed.
PidTuningResult tune_pid_gains(const PidGains& start, const PidTuningSettings& settings, bool verbose);

/// The gains as a JSON object.
std::string pid_gains_json(const PidGains& gains);

}  // namespace usv::sim
