#include "pid_tuning.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <thread>

#include "article_reference.hpp"
#include "pid_method.hpp"
#include "simulation.hpp"

namespace usv::sim {

namespace {

/// The gains of one vessel's tracker, in the order of the search vector.
constexpr std::array<double PidGains::*, 13> kTrackerGains = {
    &PidGains::along_track_gain_ps, &PidGains::surge_kp_ps,       &PidGains::surge_ki_ps2,
    &PidGains::lookahead_m,         &PidGains::los_integral_gain, &PidGains::heading_kp_ps2,
    &PidGains::heading_kd_ps,       &PidGains::heading_ki_ps3,    &PidGains::roll_kp_nmprad,
    &PidGains::roll_kd_nmsprad,     &PidGains::roll_ki_nmprads,   &PidGains::max_speed_ref_mps,
    &PidGains::los_integral_limit_m};
constexpr std::array<const char*, 13> kTrackerNames = {
    "along_track_gain_ps", "surge_kp_ps",     "surge_ki_ps2",    "lookahead_m",     "los_integral_gain",
    "heading_kp_ps2",      "heading_kd_ps",   "heading_ki_ps3",  "roll_kp_nmprad",  "roll_kd_nmsprad",
    "roll_ki_nmprads",     "max_speed_ref_mps", "los_integral_limit_m"};
/// The followers' reference settings.
constexpr std::array<double PidFormationGains::*, 3> kReferenceGains = {
    &PidFormationGains::slot_acceleration_filter_s, &PidFormationGains::heading_switch_hysteresis_m,
    &PidFormationGains::heading_switch_blend_m};
constexpr std::array<const char*, 3> kReferenceNames = {"slot_acceleration_filter_s", "heading_switch_hysteresis_m",
                                                        "heading_switch_blend_m"};
/// The LOS integral clamp is a bound, not a gain: it is not searched.
constexpr std::size_t kSearchedTrackerGains = 12;
/// A gain that is exactly zero stays searchable from this floor (not the switch widths: zero is a choice).
constexpr double kGainFloor = 1e-3;

struct CaseScore {
  double score = 0.0;
  bool diverged = false;
  std::array<VesselMetrics, 3> metrics{};
};

CaseScore score_case(const PidFormationGains& gains, double period_s, int case_id) {
  Scenario s = *paper_case(case_id);
  s.period_s = period_s;
  PidMethod method(gains);
  const RunResult run = run_simulation(s, method);
  CaseScore out;
  if (run.diverged) {
    out.diverged = true;
    return out;
  }
  for (int i = 0; i < 3; ++i) {
    const VesselMetrics& m = run.metrics[static_cast<std::size_t>(i)];
    out.metrics[static_cast<std::size_t>(i)] = m;
    const double conv = m.converged ? *m.convergence_s : s.duration_s + 100.0;
    const double late_s = std::max(0.0, conv - 1.5 * article_pid_convergence_s(case_id, i));
    out.score += 5.0 * m.msse_m + m.rmse_m + 0.02 * conv + 1.0 * late_s;
  }
  return out;
}

}  // namespace

double article_pid_convergence_s(int case_id, int vessel) {
  return article_figures(case_id, "pid", vessel)->convergence_s;
}

PidEvaluation evaluate_pid_gains(const PidFormationGains& gains, double period_s, int threads) {
  std::array<CaseScore, 3> cases;
  if (threads >= 2) {
    // Case 2 (160 s) on its own thread, cases 1 and 3 (100 s each) on the other.
    std::thread second([&] { cases[1] = score_case(gains, period_s, 2); });
    cases[0] = score_case(gains, period_s, 1);
    cases[2] = score_case(gains, period_s, 3);
    second.join();
  } else {
    for (int c = 1; c <= 3; ++c) cases[static_cast<std::size_t>(c - 1)] = score_case(gains, period_s, c);
  }
  PidEvaluation out;
  for (std::size_t c = 0; c < 3; ++c) {
    out.diverged = out.diverged || cases[c].diverged;
    out.objective += cases[c].score;
    for (std::size_t i = 0; i < 3; ++i) out.metrics[3 * c + i] = cases[c].metrics[i];
  }
  if (out.diverged) out.objective = 1e6;
  return out;
}

PidTuningResult tune_pid_gains(const PidFormationGains& start, const PidTuningSettings& settings, bool verbose) {
  std::mt19937_64 rng(settings.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const bool leader = settings.search != PidSearchSet::kFollowers;
  const bool followers = settings.search != PidSearchSet::kLeader;
  PidTuningResult best;
  best.gains = start;
  best.best = evaluate_pid_gains(start, settings.period_s, settings.threads);
  best.evaluations = 1;
  const auto mutate = [&](double& value, double sigma, double floor) { value = std::max(value, floor) * std::exp(sigma * normal(rng)); };
  double sigma = 0.3;  // in log-gain units
  for (int it = 0; it < settings.iterations; ++it) {
    PidFormationGains trial = best.gains;
    for (std::size_t k = 0; k < kSearchedTrackerGains; ++k) {
      if (leader) mutate(trial.leader.*kTrackerGains[k], sigma, kGainFloor);
      if (followers) mutate(trial.follower.*kTrackerGains[k], sigma, kGainFloor);
    }
    if (followers) {
      for (double PidFormationGains::*field : kReferenceGains) {
        if (trial.*field > 0.0) mutate(trial.*field, sigma, 0.0);
      }
    }
    const PidEvaluation eval = evaluate_pid_gains(trial, settings.period_s, settings.threads);
    ++best.evaluations;
    if (eval.objective < best.best.objective) {
      best.gains = trial;
      best.best = eval;
      sigma = std::min(sigma * 1.5, 1.0);
      if (verbose) {
        std::printf("iteration %d: objective %.4f (sigma %.3f)\n", it, eval.objective, sigma);
        (void)std::fflush(stdout);
      }
    } else {
      sigma = std::max(sigma * std::pow(1.5, -0.25), 0.05);
    }
  }
  return best;
}

bool set_pid_gain(PidFormationGains& gains, const std::string& name, double value) {
  if (name == "slot_rates_from_differentiator") {
    gains.slot_rates_from_differentiator = value != 0.0;
    return true;
  }
  for (std::size_t k = 0; k < kTrackerGains.size(); ++k) {
    if (name == std::string("leader.") + kTrackerNames[k]) {
      gains.leader.*kTrackerGains[k] = value;
      return true;
    }
    if (name == std::string("follower.") + kTrackerNames[k]) {
      gains.follower.*kTrackerGains[k] = value;
      return true;
    }
  }
  for (std::size_t k = 0; k < kReferenceGains.size(); ++k) {
    if (name == kReferenceNames[k]) {
      gains.*kReferenceGains[k] = value;
      return true;
    }
  }
  return false;
}

std::string pid_gains_json(const PidFormationGains& gains) {
  std::string out = "{";
  const auto add = [&out](const std::string& name, double value) {
    std::array<char, 128> buf{};
    (void)std::snprintf(buf.data(), buf.size(), "%s\"%s\": %.6g", out.size() > 1 ? ", " : "", name.c_str(), value);
    out += buf.data();
  };
  for (std::size_t k = 0; k < kTrackerGains.size(); ++k) add(std::string("leader.") + kTrackerNames[k], gains.leader.*kTrackerGains[k]);
  for (std::size_t k = 0; k < kTrackerGains.size(); ++k) add(std::string("follower.") + kTrackerNames[k], gains.follower.*kTrackerGains[k]);
  for (std::size_t k = 0; k < kReferenceGains.size(); ++k) add(kReferenceNames[k], gains.*kReferenceGains[k]);
  add("slot_rates_from_differentiator", gains.slot_rates_from_differentiator ? 1.0 : 0.0);
  return out + "}";
}

}  // namespace usv::sim
