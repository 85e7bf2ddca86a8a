#include "metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace usv::sim {

std::optional<double> approach_overshoot_m(const std::vector<Eigen::Vector2d>& error_m) {
  const std::size_t n = error_m.size();
  if (n == 0) {
    return std::nullopt;
  }
  std::vector<double> d(n);
  for (std::size_t k = 0; k < n; ++k) d[k] = error_m[k].norm();

  // Half-way: the first sample at which e is at most half of its largest value so far. A vessel
  // that never gets there has not reached its target.
  double peak = 0.0;
  std::size_t half = n;
  for (std::size_t k = 0; k < n; ++k) {
    peak = std::max(peak, d[k]);
    if (d[k] <= 0.5 * peak) {
      half = k;
      break;
    }
  }
  if (half == n) {
    return 0.0;
  }
  // The approach starts at the last local maximum of e before half-way (the first sample if none).
  std::size_t start = 0;
  for (std::size_t k = half; k-- > 1;) {
    if (d[k] >= d[k - 1] && d[k] >= d[k + 1]) {
      start = k;
      break;
    }
  }
  if (!(d[start] > 0.0)) {
    return 0.0;  // at the target: no direction to pass it in
  }
  const Eigen::Vector2d approach = error_m[start] / d[start];
  // s_k = e_vec(t_k) . a, positive on the side the vessel came from. The first excursion to
  // s <= 0 (the vessel passes its target) lasts until s is positive again.
  std::size_t k = start + 1;
  while (k < n && error_m[k].dot(approach) > 0.0) ++k;
  double depth = 0.0;
  for (; k < n && error_m[k].dot(approach) <= 0.0; ++k) depth = std::max(depth, -error_m[k].dot(approach));
  return depth;
}

VesselMetrics compute_metrics(const std::vector<double>& t_s, const std::vector<Eigen::Vector2d>& error_m,
                              double band_m) {
  VesselMetrics m;
  const std::size_t n = error_m.size();
  if (n == 0 || t_s.size() != n) {
    return m;
  }
  std::vector<double> e(n);
  for (std::size_t k = 0; k < n; ++k) e[k] = error_m[k].norm();
  double sum_sq = 0.0;
  for (double x : e) {
    sum_sq += x * x;
  }
  m.rmse_m = std::sqrt(sum_sq / static_cast<double>(n));
  m.max_error_m = *std::max_element(e.begin(), e.end());
  m.final_error_m = e.back();

  // Convergence: the sample after the last one outside the band (none outside: the first sample).
  std::size_t first_steady = 0;
  bool converged = e.back() < band_m;
  if (converged) {
    for (std::size_t k = n; k-- > 0;) {
      if (!(e[k] < band_m)) {
        first_steady = k + 1;
        break;
      }
    }
  }
  std::size_t mean_from = first_steady;
  if (converged) {
    m.converged = true;
    m.convergence_s = t_s[first_steady];
  } else {
    mean_from = (3 * n) / 4;
  }
  double sum = 0.0;
  for (std::size_t k = mean_from; k < n; ++k) {
    sum += e[k];
  }
  m.msse_m = sum / static_cast<double>(n - mean_from);
  m.overshoot_m = approach_overshoot_m(error_m);
  return m;
}

}  // namespace usv::sim
