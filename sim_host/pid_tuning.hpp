#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "metrics.hpp"
#include "pid/pid_gains.hpp"

namespace usv::sim {

/// Which gains the search moves (the others stay at their start).
enum class PidSearchSet { kAll, kLeader, kFollowers };

/// Settings of the PID gain search (docs/pid.md).
struct PidTuningSettings {
  int iterations = 400;
  std::uint64_t seed = 1;
  double period_s = 0.1;
  PidSearchSet search = PidSearchSet::kAll;
  int threads = 1;  ///< 1 or 2: the three cases of one evaluation run on this many threads
};

/// One evaluation: the objective and the figures of the three cases' vessels (case-major).
struct PidEvaluation {
  double objective = 0.0;
  bool diverged = false;
  std::array<VesselMetrics, 9> metrics{};
};

/// Result of the search: the best gains and their evaluation.
struct PidTuningResult {
  PidFormationGains gains;
  PidEvaluation best;
  int evaluations = 0;
};

/// The article's Method 2 convergence time (s) of case 1-3's vessel 0-2 (Tables 3-5, article_figures).
double article_pid_convergence_s(int case_id, int vessel);

/// The objective the search minimizes over the article's three cases and all vessels (docs/pid.md):
/// sum over vessels of 5 MSSE (m) + RMSE (m) + 0.02 t_c (s) + max(0, t_c - 1.5 t_article) (s),
/// t_c the convergence time, a never-converged vessel counted as converging 100 s after the end of
/// its run; a diverged run scores 1e6. t_article is the article's Method 2 convergence time.
PidEvaluation evaluate_pid_gains(const PidFormationGains& gains, double period_s, int threads = 1);

/// A (1+1) evolution strategy in the logarithm of every searched gain, from `start`, step size
/// adapted by the one-fifth rule; deterministic for a given seed (and any thread count). The
/// switch widths are searched only when nonzero at the start (zero: the article's rule, kept).
PidTuningResult tune_pid_gains(const PidFormationGains& start, const PidTuningSettings& settings, bool verbose);

/// Sets the gain named `name` (as pid_gains_json spells it: "leader.surge_kp_ps",
/// "follower.lookahead_m", "heading_switch_hysteresis_m", ...) to value; false for an unknown name.
bool set_pid_gain(PidFormationGains& gains, const std::string& name, double value);

/// The gains as a JSON object.
std::string pid_gains_json(const PidFormationGains& gains);

}  // namespace usv::sim
