#pragma once
#include <Eigen/Core>
#include <optional>
#include <vector>

namespace usv::sim {

/// The formation metrics of docs/metrics.md for one vessel's position-error signal.
struct VesselMetrics {
  double msse_m = 0.0;                     ///< mean of e after convergence (last 25 % if never converged)
  double rmse_m = 0.0;                     ///< sqrt(mean(e^2)) over the whole run
  std::optional<double> convergence_s;     ///< first t after which e < band until the end
  bool converged = false;
  std::optional<double> overshoot_m;       ///< how far the vessel first passes beyond its target (approach_overshoot_m)
  double max_error_m = 0.0;
  double final_error_m = 0.0;
};

/// Computes the metrics of the error vectors error_m[k] = e_vec(t_k) (position minus reference,
/// in the reference's frame, docs/metrics.md) at times t_s[k] (same length, at least one sample)
/// with band eps; the distance e(t_k) is |e_vec(t_k)|.
VesselMetrics compute_metrics(const std::vector<double>& t_s, const std::vector<Eigen::Vector2d>& error_m,
                              double band_m);

/// The overshoot of docs/metrics.md: the depth of the first excursion beyond the target along the
/// direction of the approach. Independent of the band; 0 when the vessel never passes its target;
/// nullopt only without samples.
std::optional<double> approach_overshoot_m(const std::vector<Eigen::Vector2d>& error_m);

}  // namespace usv::sim
