#include "metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace usv::sim {

VesselMetrics compute_metrics(const std::vector<double>& t_s, const std::vector<double>& e, double band_m) {
  VesselMetrics m;
  const std::size_t n = e.size();
  if (n == 0 || t_s.size() != n) {
    return m;
  }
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

  const auto first_in = std::find_if(e.begin(), e.end(), [band_m](double x) { return x < band_m; });
  if (first_in != e.end()) {
    m.overshoot_m = *std::max_element(first_in, e.end());
  }
  return m;
}

}  // namespace usv::sim
