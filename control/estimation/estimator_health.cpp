#include "estimation/estimator_health.hpp"

#include <algorithm>
#include <cmath>

namespace usv::est {

double last_velocity_aid_s(const std::array<double, kMeasurementKindCount>& last_fused_s) {
  double latest_s = -__builtin_huge_val();
  for (int k = 0; k < kMeasurementKindCount; ++k) {
    if (observes_velocity(static_cast<MeasurementKind>(k))) {
      latest_s = std::max(latest_s, last_fused_s[static_cast<std::size_t>(k)]);
    }
  }
  return latest_s;
}

double position_sigma_m(const EkfMatrix& p) {
  const double a = p(kX, kX);
  const double b = p(kX, kY);
  const double c = p(kY, kY);
  const double half_difference = 0.5 * (a - c);
  return std::sqrt(0.5 * (a + c) + std::hypot(half_difference, b));
}

EstimatorHealthReport assess_health(bool initialized, const EkfMatrix& p,
                                    const std::array<double, kMeasurementKindCount>& last_fused_s, double now_s,
                                    const EkfSettings& settings) {
  EstimatorHealthReport report;
  if (!initialized) {
    report.status = EstimatorHealth::kUninitialized;
    return report;
  }
  report.position_sigma_m = position_sigma_m(p);
  report.heading_sigma_rad = std::sqrt(p(kPsi, kPsi));
  report.surge_sigma_mps = std::sqrt(p(kU, kU));
  report.sway_sigma_mps = std::sqrt(p(kV, kV));
  for (int k = 0; k < kMeasurementKindCount; ++k) {
    const SensorSettings& sensor = settings.sensors[static_cast<std::size_t>(k)];
    if (!sensor.required) {
      continue;
    }
    const double age_s = now_s - last_fused_s[static_cast<std::size_t>(k)];
    report.oldest_required_age_s = std::max(report.oldest_required_age_s, age_s);
    if (age_s > sensor.timeout_s) {
      report.stale_kinds |= 1u << static_cast<unsigned>(k);
    }
  }
  report.velocity_aid_age_s = now_s - last_velocity_aid_s(last_fused_s);
  report.dead_reckoning = report.velocity_aid_age_s > settings.dead_reckoning_after_s;
  // A non-finite sigma is not below the limit.
  if (!(report.position_sigma_m <= settings.position_sigma_limit_m)) {
    report.status = EstimatorHealth::kPositionUncertain;
  } else if (report.stale_kinds != 0) {
    report.status = EstimatorHealth::kSensorStale;
  } else {
    report.status = EstimatorHealth::kHealthy;
  }
  return report;
}

}  // namespace usv::est
