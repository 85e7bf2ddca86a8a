#pragma once
/// How close the vessels came to each other (docs/metrics.md, "Separation"): the smallest
/// distance between any two vessels over a run's control instants, the pair and the time, and how
/// long some pair was closer than the safe distance.
#include <optional>
#include <vector>


namespace usv::sim {

struct StepRecord;

struct SeparationMetrics {
  std::optional<double> min_m;  ///< none with a single vessel
  int vessel_a = 0, vessel_b = 0;
  double at_s = 0.0;
  double safe_distance_m = 0.0;
  /// Control periods in which some pair was closer than safe_distance_m, times the period.
  double time_below_s = 0.0;
};

/// d_safe of ../shared/spec/fleet.md ("Separation"), centre to centre: vessels about 1.5 m long.
/// What the metrics measure against (a scenario key once the controllers keep it themselves).
inline constexpr double kSafeDistanceM = 2.5;

/// Over records[k].state[0 .. vessel_count - 1] (x, y), one record per period_s.
SeparationMetrics compute_separation(const std::vector<StepRecord>& records, int vessel_count, double period_s,
                                     double safe_distance_m);

}  // namespace usv::sim
