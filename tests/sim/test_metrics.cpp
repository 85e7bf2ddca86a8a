#include <gtest/gtest.h>

#include <cmath>

#include "metrics.hpp"

namespace usv::sim {
namespace {

std::vector<double> times(int n, double h) {
  std::vector<double> t(n);
  for (int k = 0; k < n; ++k) t[k] = k * h;
  return t;
}

TEST(Metrics, ExponentialDecayHasKnownConvergenceTimeAndMeans) {
  // e(t) = 4 exp(-t / 2) crosses 0.5 at t = 2 ln 8 = 4.1589 s; first sample below: 4.2 s.
  const auto t = times(1001, 0.1);
  std::vector<double> e;
  for (double tk : t) e.push_back(4.0 * std::exp(-tk / 2.0));
  const VesselMetrics m = compute_metrics(t, e, 0.5);
  ASSERT_TRUE(m.converged);
  EXPECT_NEAR(*m.convergence_s, 4.2, 1e-9);
  double sum = 0.0, sum_sq = 0.0;
  int n_steady = 0;
  for (std::size_t k = 0; k < e.size(); ++k) {
    sum_sq += e[k] * e[k];
    if (k >= 42) {
      sum += e[k];
      ++n_steady;
    }
  }
  EXPECT_NEAR(m.msse_m, sum / n_steady, 1e-12);
  EXPECT_NEAR(m.rmse_m, std::sqrt(sum_sq / e.size()), 1e-12);
  EXPECT_NEAR(*m.overshoot_m, 4.0 * std::exp(-2.1), 1e-12);  // the first value inside the band
  EXPECT_DOUBLE_EQ(m.max_error_m, 4.0);
}

TEST(Metrics, ConvergenceIsTheLastEntryIntoTheBand) {
  const auto t = times(11, 1.0);
  const std::vector<double> e = {2.0, 0.4, 0.3, 0.9, 0.2, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1};
  const VesselMetrics m = compute_metrics(t, e, 0.5);
  ASSERT_TRUE(m.converged);
  EXPECT_DOUBLE_EQ(*m.convergence_s, 4.0);
  EXPECT_NEAR(m.msse_m, (0.2 + 6 * 0.1) / 7.0, 1e-12);
  EXPECT_DOUBLE_EQ(*m.overshoot_m, 0.9);  // after first entering the band at t = 1
}

TEST(Metrics, NeverConvergedUsesTheLastQuarter) {
  const auto t = times(8, 1.0);
  const std::vector<double> e = {1, 1, 1, 1, 1, 1, 2, 4};
  const VesselMetrics m = compute_metrics(t, e, 0.5);
  EXPECT_FALSE(m.converged);
  EXPECT_FALSE(m.convergence_s.has_value());
  EXPECT_FALSE(m.overshoot_m.has_value());
  EXPECT_DOUBLE_EQ(m.msse_m, 3.0);
}

TEST(Metrics, InsideTheBandFromTheStart) {
  const auto t = times(5, 0.5);
  const std::vector<double> e = {0.1, 0.2, 0.3, 0.2, 0.1};
  const VesselMetrics m = compute_metrics(t, e, 0.5);
  ASSERT_TRUE(m.converged);
  EXPECT_DOUBLE_EQ(*m.convergence_s, 0.0);
  EXPECT_NEAR(m.msse_m, 0.18, 1e-12);
  EXPECT_DOUBLE_EQ(*m.overshoot_m, 0.3);
}

TEST(Metrics, BandIsConfigurable) {
  const auto t = times(4, 1.0);
  const std::vector<double> e = {3.0, 0.8, 0.7, 0.6};
  EXPECT_FALSE(compute_metrics(t, e, 0.5).converged);
  const VesselMetrics wide = compute_metrics(t, e, 1.0);
  ASSERT_TRUE(wide.converged);
  EXPECT_DOUBLE_EQ(*wide.convergence_s, 1.0);
}

}  // namespace
}  // namespace usv::sim
