#include "separation_metrics.hpp"

#include <cmath>

#include "simulation.hpp"

namespace usv::sim {

SeparationMetrics compute_separation(const std::vector<StepRecord>& records, int vessel_count, double period_s,
                                     double safe_distance_m) {
  SeparationMetrics out;
  out.safe_distance_m = safe_distance_m;
  long below = 0;
  for (const StepRecord& rec : records) {
    bool close = false;
    for (int a = 0; a < vessel_count; ++a) {
      for (int b = a + 1; b < vessel_count; ++b) {
        const State& sa = rec.state[static_cast<std::size_t>(a)];
        const State& sb = rec.state[static_cast<std::size_t>(b)];
        const double d = std::hypot(sa[kX] - sb[kX], sa[kY] - sb[kY]);
        if (!out.min_m || d < *out.min_m) {
          out.min_m = d;
          out.vessel_a = a;
          out.vessel_b = b;
          out.at_s = rec.t_s;
        }
        close = close || d < safe_distance_m;
      }
    }
    below += close ? 1 : 0;
  }
  out.time_below_s = static_cast<double>(below) * period_s;
  return out;
}

}  // namespace usv::sim
