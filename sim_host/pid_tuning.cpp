#include "pid_tuning.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <random>

#include "pid_method.hpp"
#include "simulation.hpp"

namespace usv::sim {

namespace {

/// The tuned gains, in the order of the search vector.
constexpr std::array<double PidGains::*, 13> kTunedGains = {
    &PidGains::along_track_gain_ps, &PidGains::surge_kp_ps,        &PidGains::surge_ki_ps2,
    &PidGains::lookahead_m,         &PidGains::los_integral_gain,  &PidGains::heading_kp_ps2,
    &PidGains::heading_kd_ps,       &PidGains::heading_ki_ps3,     &PidGains::roll_kp_nmprad,
    &PidGains::roll_kd_nmsprad,     &PidGains::roll_ki_nmprads,    &PidGains::slot_acceleration_filter_s,
    &PidGains::max_speed_ref_mps};
constexpr std::array<const char*, 13> kGainNames = {
    "along_track_gain_ps", "surge_kp_ps",     "surge_ki_ps2",    "lookahead_m",    "los_integral_gain",
    "heading_kp_ps2",      "heading_kd_ps",   "heading_ki_ps3",  "roll_kp_nmprad", "roll_kd_nmsprad",
    "roll_ki_nmprads",     "slot_acceleration_filter_s", "max_speed_ref_mps"};
/// A gain that is exactly zero stays searchable from this floor.
constexpr double kGainFloor = 1e-3;

}  // namespace

double pid_objective(const PidGains& gains, double period_s) {
  double total = 0.0;
  for (int c = 1; c <= 3; ++c) {
    Scenario s = *paper_case(c);
    s.period_s = period_s;
    PidMethod method(gains);
    const RunResult run = run_simulation(s, method);
    if (run.diverged) {
      return 1e6;
    }
    for (const VesselMetrics& m : run.metrics) {
      const double conv = m.converged ? *m.convergence_s : s.duration_s + 100.0;
      total += 5.0 * m.msse_m + m.rmse_m + 0.02 * conv;
    }
  }
  return total;
}

PidTuningResult tune_pid_gains(const PidGains& start, const PidTuningSettings& settings, bool verbose) {
  std::mt19937_64 rng(settings.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  PidTuningResult best;
  best.gains = start;
  best.objective = pid_objective(start, settings.period_s);
  best.evaluations = 1;
  double sigma = 0.3;  // in log-gain units
  for (int it = 0; it < settings.iterations; ++it) {
    PidGains trial = best.gains;
    for (double PidGains::*field : kTunedGains) {
      const double base = std::max(best.gains.*field, kGainFloor);
      trial.*field = base * std::exp(sigma * normal(rng));
    }
    const double objective = pid_objective(trial, settings.period_s);
    ++best.evaluations;
    if (objective < best.objective) {
      best.gains = trial;
      best.objective = objective;
      sigma = std::min(sigma * 1.5, 1.0);
      if (verbose) {
        std::printf("iteration %d: objective %.4f (sigma %.3f)\n", it, objective, sigma);
        std::fflush(stdout);
      }
    } else {
      sigma = std::max(sigma * std::pow(1.5, -0.25), 0.05);
    }
  }
  return best;
}

std::string pid_gains_json(const PidGains& gains) {
  std::string out = "{";
  for (std::size_t k = 0; k < kTunedGains.size(); ++k) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s\"%s\": %.6g", k == 0 ? "" : ", ", kGainNames[k], gains.*kTunedGains[k]);
    out += buf;
  }
  char buf[96];
  std::snprintf(buf, sizeof buf, ", \"los_integral_limit_m\": %.6g}", gains.los_integral_limit_m);
  return out + buf;
}

}  // namespace usv::sim
