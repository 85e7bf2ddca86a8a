#include "lockstep_soak.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace usv::sim {

namespace {

/// Uniform in [lo, hi] from 53 random bits (the same on every standard library).
double uniform(std::mt19937_64& rng, double lo, double hi) {
  const double unit = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return lo + (hi - lo) * unit;
}

constexpr FaultKind kAllKinds[] = {FaultKind::kDrop,           FaultKind::kCorrupt,       FaultKind::kDuplicateFast,
                                   FaultKind::kGnssOutage,     FaultKind::kAttitudeOutage, FaultKind::kLeaderOutage,
                                   FaultKind::kUnknownSource,  FaultKind::kNan};

bool has_percent(FaultKind k) {
  return k == FaultKind::kDrop || k == FaultKind::kCorrupt || k == FaultKind::kDuplicateFast;
}
bool has_vessel(FaultKind k) {
  return k == FaultKind::kGnssOutage || k == FaultKind::kAttitudeOutage || k == FaultKind::kNan;
}

}  // namespace

std::vector<LockstepFault> random_fault_schedule(const SoakSettings& settings, double run_duration_s) {
  std::mt19937_64 rng(settings.seed);
  std::vector<LockstepFault> faults;
  constexpr std::uint64_t kKinds = sizeof(kAllKinds) / sizeof(kAllKinds[0]);
  for (double start = settings.first_s; start + 2.0 * settings.max_duration_s + settings.recovery_s <= run_duration_s;
       start += settings.every_s) {
    LockstepFault f;
    f.kind = kAllKinds[rng() % kKinds];
    f.start_s = start;
    f.duration_s = std::round(uniform(rng, settings.min_duration_s, settings.max_duration_s) * 10.0) / 10.0;
    const std::uint64_t vessel_draw = rng() % 4;  // drawn for every kind, so kinds do not shift the sequence
    const double percent_draw = uniform(rng, 1.0, settings.max_percent);
    f.vessel = has_vessel(f.kind) ? static_cast<int>(vessel_draw) - 1 : -1;
    f.percent = has_percent(f.kind) ? std::round(percent_draw * 10.0) / 10.0 : 0.0;
    faults.push_back(f);
  }
  return faults;
}

std::vector<FaultOutcome> fault_outcomes(const RunResult& run, const std::vector<StatusRecord>& history,
                                         const std::vector<LockstepFault>& faults, double band_m, double recovery_s) {
  std::vector<FaultOutcome> out;
  for (std::size_t k = 0; k < faults.size(); ++k) {
    const LockstepFault& f = faults[k];
    const double window_end = k + 1 < faults.size() ? faults[k + 1].start_s : 1e300;
    const double deadline_s = f.end_s() + recovery_s + f.duration_s;
    // Latest bad instant in (end, window_end): outside the band or any status not tracking.
    double last_bad = f.end_s();
    bool any = false;
    for (const StepRecord& rec : run.records) {
      if (rec.t_s < f.end_s() || rec.t_s >= window_end) continue;
      any = any || rec.t_s >= deadline_s;  // something to judge after the deadline
      for (int i = 0; i < run.scenario.vessel_count(); ++i) {
        if (!(rec.error_m[static_cast<std::size_t>(i)] < band_m)) last_bad = std::max(last_bad, rec.t_s);
      }
    }
    for (const StatusRecord& r : history) {
      if (r.t_s < f.end_s() || r.t_s >= window_end) continue;
      if (r.status.mode != can::ControllerMode::kTracking) last_bad = std::max(last_bad, r.t_s);
    }
    FaultOutcome o;
    o.fault = f;
    o.recovered_after_s = last_bad - f.end_s();
    o.recovered = any && last_bad < deadline_s;
    if (!o.recovered) o.recovered_after_s = std::nan("");
    out.push_back(o);
  }
  return out;
}

}  // namespace usv::sim
