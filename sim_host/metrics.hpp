#pragma once
#include <optional>
#include <vector>

namespace usv::sim {

/// The formation metrics of docs/metrics.md for one vessel's position-error signal e(t_k).
struct VesselMetrics {
  double msse_m = 0.0;                     ///< mean of e after convergence (last 25 % if never converged)
  double rmse_m = 0.0;                     ///< sqrt(mean(e^2)) over the whole run
  std::optional<double> convergence_s;     ///< first t after which e < band until the end
  bool converged = false;
  std::optional<double> overshoot_m;       ///< max e after e first enters the band
  double max_error_m = 0.0;
  double final_error_m = 0.0;
};

/// Computes the metrics of samples e[k] at times t[k] (same length, at least one sample) with band eps.
VesselMetrics compute_metrics(const std::vector<double>& t_s, const std::vector<double>& error_m, double band_m);

}  // namespace usv::sim
