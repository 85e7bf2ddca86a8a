// Filter consistency (Bar-Shalom): over 50 Monte Carlo runs of the article's case 1 with the
// process noise the filter assumes (matched mode, estimation_sim.hpp), the run-averaged NEES of
// the 10 estimated states lies inside its two-sided 95 % chi-square bounds
// [chi2(0.025, 50 n), chi2(0.975, 50 n)] / 50, and each kind's mean NIS is 1 within the bounds of
// its own count. The figures are printed (docs/estimation.md quotes them).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "estimation_sim.hpp"

namespace usv::est::test {
namespace {

struct MonteCarloFigures {
  std::vector<double> nees_mean;   ///< run-averaged NEES at each sample time
  double nees_time_mean = 0.0;     ///< its mean over the sample times
  EkfVector error_to_variance = EkfVector::Zero();  ///< mean e_i^2 / mean P_ii per state
  std::array<double, kMeasurementKindCount> nis_sum{};
  std::array<double, kMeasurementKindCount> fused{};
  std::array<double, kMeasurementKindCount> rejected{};
};

/// NEES every 0.5 s of horizon time from settle_s to the end of the runs; base's seed is replaced
/// by 5000 + run. position_variance_m2 > 0 replaces every position fix's declared variance.
MonteCarloFigures monte_carlo(int runs, const RunConfig& base, const EkfSettings& settings, double settle_s,
                              double position_variance_m2 = 0.0) {
  MonteCarloFigures f;
  EkfVector error_sq = EkfVector::Zero(), variance = EkfVector::Zero();
  for (int run = 0; run < runs; ++run) {
    RunConfig config = base;
    config.seed = 5000 + static_cast<std::uint64_t>(run);
    CaseOneRun sim(config);
    if (position_variance_m2 > 0.0) {
      sim.tamper = [position_variance_m2](Measurement& m) {
        if (m.kind == MeasurementKind::kPositionNorth || m.kind == MeasurementKind::kPositionEast) {
          m.variance = position_variance_m2;
        }
        return true;
      };
    }
    VesselEkf filter(VesselParams{}, settings);
    filter.reset(0.0);
    std::size_t sample = 0;
    while (sim.advance(filter)) {
      const double t = filter.horizon_time_s();
      const double half_seconds = 2.0 * t;
      if (t < settle_s - 1e-9 || std::abs(half_seconds - std::round(half_seconds)) > 1e-6) continue;
      const EkfVector truth = sim.truth_at(t);
      if (f.nees_mean.size() <= sample) f.nees_mean.push_back(0.0);
      f.nees_mean[sample++] += nees(filter.horizon_state(), filter.horizon_covariance(), truth) / runs;
      EkfVector e = filter.horizon_state() - truth;
      error_sq += e.cwiseAbs2();
      variance += filter.horizon_covariance().diagonal();
    }
    for (int k = 0; k < kMeasurementKindCount; ++k) {
      const KindCounters& c = filter.counters(static_cast<MeasurementKind>(k));
      f.nis_sum[static_cast<std::size_t>(k)] += c.nis_sum;
      f.fused[static_cast<std::size_t>(k)] += c.fused;
      f.rejected[static_cast<std::size_t>(k)] += c.rejected_by_gate;
    }
  }
  for (double x : f.nees_mean) f.nees_time_mean += x / static_cast<double>(f.nees_mean.size());
  f.error_to_variance = error_sq.cwiseQuotient(variance);
  return f;
}

void print(const char* title, const MonteCarloFigures& f, double low, double high) {
  int inside = 0;
  for (double x : f.nees_mean) inside += (x >= low && x <= high) ? 1 : 0;
  std::printf("%s: mean NEES %.2f (bounds %.2f .. %.2f), %d of %zu sample times inside\n  mean e^2 / P per state:",
              title, f.nees_time_mean, low, high, inside, f.nees_mean.size());
  for (int j = 0; j < kEkfStateDim; ++j) std::printf(" %.2f", f.error_to_variance[j]);
  std::printf("\n  mean NIS per kind (fused, gate rejections):");
  for (int k = 0; k < kMeasurementKindCount; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (f.fused[i] > 0) std::printf(" %d: %.3f (%.0f, %.0f)", k, f.nis_sum[i] / f.fused[i], f.fused[i], f.rejected[i]);
  }
  std::printf("\n");
}

TEST(FilterConsistency, NeesOfFiftyMonteCarloRunsIsInsideItsChiSquareBounds) {
  const int runs = 50;
  const double n = kEstimatedDim;
  const double low = chi_square_quantile(0.025, runs * n) / runs;
  const double high = chi_square_quantile(0.975, runs * n) / runs;
  EXPECT_NEAR(low, 439.936 / 50, 1e-3);  // chi2(0.025, 500) / 50 (mpmath)
  EXPECT_NEAR(high, 563.8515 / 50, 1e-3);
  const MonteCarloFigures f = monte_carlo(runs, RunConfig{}, EkfSettings{}, 10.0);
  print("matched noise, 50 runs", f, low, high);
  // 10 s .. 99.5 s every 0.5 s: the horizon ends the 100 s run fusion_delay_s (0.1 s) behind.
  ASSERT_EQ(f.nees_mean.size(), 180u);
  // The time average of the run averages, and at least 90 % of the 181 sample times (a consistent
  // filter has 95 % in expectation; neighbouring samples are correlated).
  EXPECT_GE(f.nees_time_mean, low);
  EXPECT_LE(f.nees_time_mean, high);
  int inside = 0;
  for (double x : f.nees_mean) inside += (x >= low && x <= high) ? 1 : 0;
  EXPECT_GE(inside, static_cast<int>(0.9 * static_cast<double>(f.nees_mean.size())));
  // Mean NIS per kind inside the two-sided 99 % bounds of chi2(N) / N for its N fused scalars
  // (the gate truncates the distribution at 15.1: E[NIS] = 0.998 instead of 1).
  for (int k = 0; k < kMeasurementKindCount; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (f.fused[i] == 0) continue;
    const double count = f.fused[i];
    EXPECT_GE(f.nis_sum[i] / count, chi_square_quantile(0.005, count) / count) << "kind " << k;
    EXPECT_LE(f.nis_sum[i] / count, chi_square_quantile(0.995, count) / count) << "kind " << k;
  }
}

}  // namespace
}  // namespace usv::est::test

namespace usv::est::test {
namespace {

TEST(FilterConsistency, ObserverDrivenRunsStayNearTheirChiSquareBounds) {
  // The vessel's arrangement: d_hat from the disturbance observer running on the filter's output
  // (its error is not the process the filter assumes, only modelled by it). 10 runs; the
  // run-averaged NEES is pinned within [low, 1.25 high] of the 95 % bounds, each kind's mean NIS
  // within 0.8 .. 1.25 (figures in docs/estimation.md).
  const int runs = 10;
  const double n = kEstimatedDim;
  const double low = chi_square_quantile(0.025, runs * n) / runs;
  const double high = chi_square_quantile(0.975, runs * n) / runs;
  RunConfig config;
  config.observer_d_hat = true;
  const MonteCarloFigures f = monte_carlo(runs, config, EkfSettings{}, 10.0);
  print("observer d_hat, 10 runs", f, low, high);
  EXPECT_GE(f.nees_time_mean, low);
  EXPECT_LE(f.nees_time_mean, 1.25 * high);
  for (int k = 0; k < kMeasurementKindCount; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (f.fused[i] == 0) continue;
    EXPECT_GE(f.nis_sum[i] / f.fused[i], 0.8) << "kind " << k;
    EXPECT_LE(f.nis_sum[i] / f.fused[i], 1.25) << "kind " << k;
  }
}

}  // namespace
}  // namespace usv::est::test

namespace usv::est::test {
namespace {

// A receiver whose error wanders (5 cm over 30 s beside 1.5 cm of white noise, sbas-like in
// shape, rtk-like in size). The filter that declares the wander (its consider states w_x, w_y)
// stays consistent; the filter that takes the whole error as white, the usual shortcut, averages
// the wander away and is overconfident in position: its NEES leaves the bounds upwards.
RunConfig wandering_receiver() {
  RunConfig config;
  config.gnss_wander_sigma_m = 0.05;
  config.gnss_wander_time_s = 30.0;
  return config;
}

TEST(FilterConsistency, WanderingGnssErrorAsConsiderStatesIsConsistent) {
  const int runs = 50;
  const double low = chi_square_quantile(0.025, runs * kEstimatedDim) / runs;
  const double high = chi_square_quantile(0.975, runs * kEstimatedDim) / runs;
  const RunConfig config = wandering_receiver();
  EkfSettings settings;
  settings.process_noise.gnss_wander_sigma_m = config.gnss_wander_sigma_m;
  settings.process_noise.gnss_wander_time_s = config.gnss_wander_time_s;
  const MonteCarloFigures f = monte_carlo(runs, config, settings, 10.0);
  print("wandering GNSS, declared, 50 runs", f, low, high);
  EXPECT_GE(f.nees_time_mean, low);
  EXPECT_LE(f.nees_time_mean, high);
  // Position in particular: its error is mostly the wander, which the fixes cannot average down.
  for (const int i : {int{kX}, int{kY}}) {
    EXPECT_GT(f.error_to_variance[i], 0.7) << i;
    EXPECT_LT(f.error_to_variance[i], 1.4) << i;
  }
}

TEST(FilterConsistency, WanderingGnssErrorTakenAsWhiteIsOverconfident) {
  const int runs = 20;
  const double high = chi_square_quantile(0.975, runs * kEstimatedDim) / runs;
  const RunConfig config = wandering_receiver();
  const double white_m = config.sensors.gnss_position.sigma;
  const double all_as_white_m2 = white_m * white_m + config.gnss_wander_sigma_m * config.gnss_wander_sigma_m;
  const MonteCarloFigures f = monte_carlo(runs, config, EkfSettings{}, 10.0, all_as_white_m2);
  print("wandering GNSS, taken as white, 20 runs", f, 0.0, high);
  EXPECT_GT(f.nees_time_mean, high);
  for (const int i : {int{kX}, int{kY}}) EXPECT_GT(f.error_to_variance[i], 2.0) << i;
}

}  // namespace
}  // namespace usv::est::test
