// The estimator against the independent truth of the case 1 bench (estimation_sim.hpp) where it
// matters on the vessel:
//  - a GNSS outage: dead reckoning on the model and the gyros, the covariance growing as the
//    actual error grows (NEES over Monte Carlo runs inside its chi-square bounds through the
//    outage), the health saying so, recovery when the fixes return;
//  - outliers: injected gross errors rejected by the gates and counted, the estimate exactly the
//    one of the run in which those measurements never arrived;
//  - no heap in the step, and the work of a step within VesselEkf::work_bound().
// The figures are printed (docs/estimation.md quotes them).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "alloc_counter.hpp"
#include "common/angles.hpp"
#include "estimation/measurement_model.hpp"
#include "estimation_sim.hpp"

namespace usv::est::test {
namespace {

/// NEES of the position block (x, y) alone: 2 degrees of freedom.
double position_nees(const EkfVector& estimate, const EkfMatrix& p, const EkfVector& truth) {
  const Eigen::Vector2d e = (estimate - truth).head<2>();
  const Eigen::Matrix2d pp = p.topLeftCorner<2, 2>();
  return e.dot(pp.ldlt().solve(e));
}

struct OutageFigures {
  std::vector<double> time_s;        ///< sample times (horizon), every 0.25 s from start - 2 s to end + 5 s
  std::vector<double> nees_mean;     ///< run-averaged NEES of the 10 estimated states
  std::vector<double> pos_nees_mean; ///< run-averaged NEES of the position (2 dof)
  std::vector<double> rms_error_m;   ///< RMS over the runs of the horizontal position error
  std::vector<double> rms_sigma_m;   ///< RMS over the runs of sqrt(P_xx + P_yy)
  std::vector<double> dead_reckoning_fraction;
  std::vector<double> usable_fraction;
};

OutageFigures outage_monte_carlo(int runs, double start_s, double length_s, bool observer_d_hat,
                                 double duration_s) {
  OutageFigures f;
  const double first_s = start_s - 2.0, last_s = start_s + length_s + 5.0;
  const int samples = static_cast<int>(std::lround((last_s - first_s) / 0.25)) + 1;
  f.time_s.resize(static_cast<std::size_t>(samples));
  for (int i = 0; i < samples; ++i) f.time_s[static_cast<std::size_t>(i)] = first_s + 0.25 * i;
  for (std::vector<double>* v : {&f.nees_mean, &f.pos_nees_mean, &f.rms_error_m, &f.rms_sigma_m,
                                 &f.dead_reckoning_fraction, &f.usable_fraction}) {
    v->assign(static_cast<std::size_t>(samples), 0.0);
  }
  for (int run = 0; run < runs; ++run) {
    RunConfig config;
    config.seed = 7000 + static_cast<std::uint64_t>(run);
    config.duration_s = duration_s;
    config.observer_d_hat = observer_d_hat;
    config.gnss_outage_start_s = start_s;
    config.gnss_outage_end_s = start_s + length_s;
    CaseOneRun sim(config);
    VesselEkf filter(VesselParams{}, EkfSettings{});
    filter.reset(0.0);
    while (sim.advance(filter)) {
      const double t = filter.horizon_time_s();
      const double k = (t - first_s) / 0.25;
      if (t < first_s - 1e-9 || t > last_s + 1e-9 || std::abs(k - std::round(k)) > 1e-6) continue;
      const auto i = static_cast<std::size_t>(std::lround(k));
      const EkfVector truth = sim.truth_at(t);
      const EkfVector& s = filter.horizon_state();
      const EkfMatrix& p = filter.horizon_covariance();
      f.nees_mean[i] += nees(s, p, truth) / runs;
      f.pos_nees_mean[i] += position_nees(s, p, truth) / runs;
      f.rms_error_m[i] += (s - truth).head<2>().squaredNorm() / runs;
      f.rms_sigma_m[i] += (p(kX, kX) + p(kY, kY)) / runs;
      const EstimatorHealthReport h = filter.health();
      f.dead_reckoning_fraction[i] += (h.dead_reckoning ? 1.0 : 0.0) / runs;
      f.usable_fraction[i] += (h.usable() ? 1.0 : 0.0) / runs;
    }
  }
  for (double& x : f.rms_error_m) x = std::sqrt(x);
  for (double& x : f.rms_sigma_m) x = std::sqrt(x);
  return f;
}

void print_outage(const char* title, const OutageFigures& f) {
  std::printf("%s\n  t (s)   NEES10  NEESxy  RMS err (m)  RMS sigma (m)  dead reckoning  usable\n", title);
  for (std::size_t i = 0; i < f.time_s.size(); i += 4) {
    std::printf("  %6.2f  %6.2f  %6.2f  %10.4f  %12.4f  %8.2f  %8.2f\n", f.time_s[i], f.nees_mean[i],
                f.pos_nees_mean[i], f.rms_error_m[i], f.rms_sigma_m[i], f.dead_reckoning_fraction[i],
                f.usable_fraction[i]);
  }
}

std::size_t index_at(const OutageFigures& f, double t_s) {
  return static_cast<std::size_t>(std::lround((t_s - f.time_s.front()) / 0.25));
}

TEST(GnssOutage, CovarianceGrowsAsTheErrorOfFiftyMonteCarloRunsThroughAFiveSecondOutage) {
  const int runs = 50;
  const double start_s = 40.0, length_s = 5.0;
  const OutageFigures f = outage_monte_carlo(runs, start_s, length_s, false, start_s + length_s + 6.0);
  print_outage("5 s GNSS outage from 40 s, matched noise, 50 runs", f);
  const double low10 = chi_square_quantile(0.025, runs * 10.0) / runs;
  const double high10 = chi_square_quantile(0.975, runs * 10.0) / runs;
  const double low2 = chi_square_quantile(0.025, runs * 2.0) / runs;
  const double high2 = chi_square_quantile(0.975, runs * 2.0) / runs;
  // Samples during the outage (the fixes stop at the horizon's 40 s) and up to 5 s after it.
  int inside10 = 0, inside2 = 0, count = 0;
  double nees10 = 0.0, nees2 = 0.0;
  for (std::size_t i = index_at(f, start_s); i < f.time_s.size(); ++i) {
    inside10 += (f.nees_mean[i] >= low10 && f.nees_mean[i] <= high10) ? 1 : 0;
    inside2 += (f.pos_nees_mean[i] >= low2 && f.pos_nees_mean[i] <= high2) ? 1 : 0;
    nees10 += f.nees_mean[i];
    nees2 += f.pos_nees_mean[i];
    ++count;
  }
  nees10 /= count;
  nees2 /= count;
  std::printf("  during and after: mean NEES10 %.2f (%.2f .. %.2f), %d of %d inside; NEESxy %.2f (%.2f .. %.2f), %d inside\n",
              nees10, low10, high10, inside10, count, nees2, low2, high2, inside2);
  EXPECT_GE(nees10, low10);
  EXPECT_LE(nees10, high10);
  EXPECT_GE(nees2, low2);
  EXPECT_LE(nees2, high2);
  // Neighbouring samples are strongly correlated through an outage: 80 % of them inside.
  EXPECT_GE(inside10, static_cast<int>(0.8 * count));
  EXPECT_GE(inside2, static_cast<int>(0.8 * count));
  // The covariance grows during the outage, and the error with it; the sigma follows the error.
  const std::size_t before = index_at(f, start_s), end = index_at(f, start_s + length_s);
  EXPECT_GT(f.rms_sigma_m[end], 5.0 * f.rms_sigma_m[before]);
  EXPECT_GT(f.rms_error_m[end], 5.0 * f.rms_error_m[before]);
  for (std::size_t i = before; i <= end; ++i) {
    EXPECT_GT(f.rms_error_m[i] / f.rms_sigma_m[i], 0.75) << f.time_s[i];
    EXPECT_LT(f.rms_error_m[i] / f.rms_sigma_m[i], 1.33) << f.time_s[i];
  }
  // Health: dead reckoning from 0.5 s into the outage to the first fix after it.
  // (Fractions of 50 runs: sums of 1/50, so "all" is > 0.999.)
  EXPECT_LT(f.dead_reckoning_fraction[index_at(f, start_s - 0.5)], 0.001);
  EXPECT_GT(f.dead_reckoning_fraction[index_at(f, start_s + 0.75)], 0.999);
  EXPECT_GT(f.dead_reckoning_fraction[index_at(f, start_s + length_s - 0.25)], 0.999);
  EXPECT_LT(f.dead_reckoning_fraction[index_at(f, start_s + length_s + 0.5)], 0.001);
  // Recovered: the position sigma back near its value before the outage 5 s after it, usable.
  EXPECT_LT(f.rms_sigma_m.back(), 2.0 * f.rms_sigma_m[before]);
  EXPECT_GT(f.usable_fraction.back(), 0.999);
}

TEST(GnssOutage, ThirtySecondOutageEndsUsabilityWithTheObserverHolding) {
  // The vessel's arrangement: d_hat from the disturbance observer on the filter's output,
  // holding while the filter dead-reckons. The position sigma passes position_sigma_limit_m
  // during the outage (the failsafe's signal) and the estimate is usable again after it.
  const int runs = 10;
  const double start_s = 40.0, length_s = 30.0;
  const OutageFigures f = outage_monte_carlo(runs, start_s, length_s, true, start_s + length_s + 6.0);
  print_outage("30 s GNSS outage from 40 s, observer d_hat, 10 runs", f);
  std::size_t unusable_at = f.time_s.size();
  for (std::size_t i = index_at(f, start_s); i < f.time_s.size(); ++i) {
    if (f.usable_fraction[i] < 0.999) {
      unusable_at = i;
      break;
    }
  }
  ASSERT_LT(unusable_at, index_at(f, start_s + length_s));
  std::printf("30 s outage, observer d_hat, %d runs: first unusable %.2f s into it; RMS error / sigma at 2.5 s %.3f / %.3f m, at 5 s %.3f / %.3f m, at 10 s %.3f / %.3f m, at 30 s %.2f / %.2f m\n",
              runs, f.time_s[unusable_at] - start_s, f.rms_error_m[index_at(f, start_s + 2.5)],
              f.rms_sigma_m[index_at(f, start_s + 2.5)], f.rms_error_m[index_at(f, start_s + 5.0)],
              f.rms_sigma_m[index_at(f, start_s + 5.0)], f.rms_error_m[index_at(f, start_s + 10.0)],
              f.rms_sigma_m[index_at(f, start_s + 10.0)], f.rms_error_m[index_at(f, start_s + length_s)],
              f.rms_sigma_m[index_at(f, start_s + length_s)]);
  EXPECT_GT(f.time_s[unusable_at] - start_s, 2.0);
  EXPECT_LT(f.usable_fraction[index_at(f, start_s + length_s - 0.25)], 0.001);
  EXPECT_GT(f.usable_fraction.back(), 0.999);
  // Not consistent over 30 s of an observer that holds (the held d_hat's error is a ramp, not
  // the random walk the filter assumes): the position NEES at the end of the outage is about
  // twice its 99.9 % bound (9.6 against 4.5 measured: the error across the ellipse's narrow
  // axis 1.5 times its sigma). Pinned within a factor 3, and consistent again after the
  // outage (no divergence of the roll channel: held_noise_after_s).
  const double high2 = chi_square_quantile(0.999, runs * 2.0) / runs;
  EXPECT_LT(f.pos_nees_mean[index_at(f, start_s + length_s - 0.25)], 3.0 * high2);
  EXPECT_LT(f.pos_nees_mean.back(), high2);
  EXPECT_LT(f.nees_mean.back(), chi_square_quantile(0.999, runs * 10.0) / runs);
}

// ---------------------------------------------------------------------------------------------
// Outliers

struct Injection {
  MeasurementKind kind;
  int every;      ///< every n-th measurement of the kind (after settle_s)
  double offset;  ///< added to the value (unit of the kind)
};

/// Gross errors of every standard kind: a multipath jump, a compass glitch, a gyro spike...
constexpr std::array<Injection, 8> kInjections{{
    {MeasurementKind::kPositionNorth, 17, 8.0},
    {MeasurementKind::kPositionEast, 23, -6.0},
    {MeasurementKind::kHeading, 19, 0.6},
    {MeasurementKind::kAttitudeRoll, 29, 0.3},
    {MeasurementKind::kRateOfTurn, 31, 0.3},
    {MeasurementKind::kRollRate, 37, -0.4},
    {MeasurementKind::kSpeedOverGround, 13, 3.0},
    {MeasurementKind::kCourseOverGround, 11, 1.5},
}};

struct OutlierRun {
  std::array<int, kMeasurementKindCount> injected{};
  EkfVector s = EkfVector::Zero();
  EkfMatrix p = EkfMatrix::Zero();
  State output = State::Zero();
  std::array<KindCounters, kMeasurementKindCount> counters{};
  double max_position_error_m = 0.0;
};

/// Case 1 for 60 s; after settle_s, the injections' measurements carry their offset (drop =
/// false) or never arrive (drop = true).
OutlierRun run_with_outliers(std::uint64_t seed, bool drop) {
  const double settle_s = 5.0;
  RunConfig config;
  config.seed = seed;
  config.duration_s = 60.0;
  CaseOneRun sim(config);
  VesselEkf filter(VesselParams{}, EkfSettings{});
  filter.reset(0.0);
  OutlierRun out;
  std::array<int, kMeasurementKindCount> seen{};
  sim.tamper = [&](Measurement& m) {
    if (m.time_s < settle_s) return true;
    for (const Injection& i : kInjections) {
      if (i.kind != m.kind) continue;
      const auto k = static_cast<std::size_t>(kind_index(m.kind));
      if (++seen[k] % i.every != 0) return true;
      ++out.injected[k];
      if (drop) return false;
      m.value += i.offset;
      if (is_angle_kind(m.kind)) m.value = wrap_angle_rad(m.value);
    }
    return true;
  };
  while (sim.advance(filter)) {
    if (filter.horizon_time_s() > settle_s) {
      const EkfVector truth = sim.truth_at(filter.horizon_time_s());
      out.max_position_error_m =
          std::max(out.max_position_error_m, (filter.horizon_state() - truth).head<2>().norm());
    }
  }
  out.s = filter.horizon_state();
  out.p = filter.horizon_covariance();
  out.output = filter.state();
  for (int k = 0; k < kMeasurementKindCount; ++k) {
    out.counters[static_cast<std::size_t>(k)] = filter.counters(static_cast<MeasurementKind>(k));
  }
  return out;
}

TEST(Outliers, AreRejectedCountedAndLeaveTheEstimateAsIfTheyHadNeverArrived) {
  for (const std::uint64_t seed : {11u, 12u, 13u}) {
    const OutlierRun with = run_with_outliers(seed, false);
    const OutlierRun without = run_with_outliers(seed, true);
    int injected = 0;
    for (int k = 0; k < kMeasurementKindCount; ++k) {
      const auto i = static_cast<std::size_t>(k);
      injected += with.injected[i];
      ASSERT_EQ(with.injected[i], without.injected[i]);
      // Every outlier rejected by its gate, counted on its kind, nothing else changed.
      EXPECT_EQ(with.counters[i].rejected_by_gate, without.counters[i].rejected_by_gate + with.injected[i])
          << "seed " << seed << " kind " << k;
      EXPECT_EQ(with.counters[i].fused, without.counters[i].fused) << "seed " << seed << " kind " << k;
      EXPECT_EQ(with.counters[i].skipped, without.counters[i].skipped) << "seed " << seed << " kind " << k;
      EXPECT_EQ(with.counters[i].resets, 0u) << "seed " << seed << " kind " << k;
      EXPECT_NEAR(with.counters[i].nis_sum, without.counters[i].nis_sum, 1e-4 * without.counters[i].nis_sum)
          << "seed " << seed << " kind " << k;
    }
    // The estimate is that of the run in which the outliers never arrived, up to the
    // discretization: a rejected measurement still splits the substep at its time (1e-4 of a
    // sigma measured).
    for (int a = 0; a < kEstimatedDim; ++a) {
      const double sigma_a = std::sqrt(without.p(a, a));
      EXPECT_LT(std::abs(with.s[a] - without.s[a]), 1e-3 * sigma_a) << "seed " << seed << " state " << a;
      if (a < kStateDim) {
        EXPECT_LT(std::abs(with.output[a] - without.output[a]), 1e-3 * sigma_a) << "seed " << seed << " state " << a;
      }
      for (int b = 0; b < kEkfStateDim; ++b) {
        // LE: the wander's block is exactly 0 on this white-noise bench.
        EXPECT_LE(std::abs(with.p(a, b) - without.p(a, b)), 1e-3 * sigma_a * std::sqrt(without.p(b, b)))
            << "seed " << seed << " P " << a << ", " << b;
      }
    }
    EXPECT_NEAR(with.max_position_error_m, without.max_position_error_m, 1e-4) << seed;
    EXPECT_LT(with.max_position_error_m, 0.1) << seed;
    EXPECT_GT(injected, 250) << seed;
    std::printf("seed %u: %d outliers injected, all rejected; max position error %.4f m (as without them)\n",
                static_cast<unsigned>(seed), injected, with.max_position_error_m);
  }
}

TEST(Outliers, APersistentGnssJumpResetsThePositionAfterItsRunOfRejections) {
  // A 20 m jump of every fix from 30 s (a wrong datum, a spoofer): the first
  // reset_after_rejections fixes are rejected, then the position is reset to the fixes, counted,
  // and the filter follows them (fusing again) instead of gating them out for ever.
  RunConfig config;
  config.seed = 21;
  config.duration_s = 45.0;
  CaseOneRun sim(config);
  VesselEkf filter(VesselParams{}, EkfSettings{});
  filter.reset(0.0);
  sim.tamper = [](Measurement& m) {
    if (m.time_s >= 30.0 && m.kind == MeasurementKind::kPositionNorth) m.value += 20.0;
    return true;
  };
  std::uint32_t fused_at_30 = 0, rejected_at_30 = 0;
  while (sim.advance(filter)) {
    if (std::abs(filter.horizon_time_s() - 29.95) < 1e-9) {
      fused_at_30 = filter.counters(MeasurementKind::kPositionNorth).fused;
      rejected_at_30 = filter.counters(MeasurementKind::kPositionNorth).rejected_by_gate;
    }
  }
  const KindCounters& c = filter.counters(MeasurementKind::kPositionNorth);
  std::printf("20 m jump at 30 s: %u rejections before it, %u after, %u reset(s)\n", rejected_at_30,
              c.rejected_by_gate - rejected_at_30, c.resets);
  EXPECT_EQ(c.resets, 1u);
  EXPECT_EQ(c.rejected_by_gate - rejected_at_30, 10u);
  EXPECT_GT(c.fused, fused_at_30 + 100u);
  const EkfVector truth = sim.truth_at(filter.horizon_time_s());
  EXPECT_NEAR(filter.horizon_state()[kX], truth[kX] + 20.0, 0.1);
  EXPECT_NEAR(filter.horizon_state()[kY], truth[kY], 0.1);
  EXPECT_TRUE(filter.health().usable());
}

// ---------------------------------------------------------------------------------------------
// Heap and work

TEST(VesselEkfResources, StepsWithoutHeapThroughOutagesOutliersAndResets) {
  // Every path of the step in one run: initialization, fusion of every kind, gate rejections, a
  // reset after a run of them, a GNSS outage (dead reckoning, the held model), recovery.
  RunConfig config;
  config.seed = 31;
  config.duration_s = 60.0;
  config.gnss_outage_start_s = 20.0;
  config.gnss_outage_end_s = 28.0;
  config.sensors.speed_log.enabled = true;
  CaseOneRun sim(config);
  VesselEkf filter(VesselParams{}, EkfSettings{});
  int n = 0;
  sim.tamper = [&n](Measurement& m) {
    ++n;
    if (n % 41 == 0) m.value += 5.0;
    if (m.time_s >= 40.0 && m.kind == MeasurementKind::kPositionEast) m.value -= 15.0;
    return true;
  };
  usv::test::AllocationCounter counter;
  Eigen::internal::set_is_malloc_allowed(false);
  filter.reset(0.0);
  while (sim.advance(filter)) {
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_EQ(counter.deallocations(), 0u);
  EXPECT_TRUE(filter.initialized());
  EXPECT_GT(filter.counters(MeasurementKind::kHeading).rejected_by_gate, 0u);
  EXPECT_EQ(filter.counters(MeasurementKind::kPositionEast).resets, 1u);
  EXPECT_GT(filter.counters(MeasurementKind::kLogSway).fused, 0u);
}

void expect_within(const StepWork& w, const StepWork& bound) {
  EXPECT_LE(w.horizon_steps, bound.horizon_steps);
  EXPECT_LE(w.measurements, bound.measurements);
  EXPECT_LE(w.covariance_substeps, bound.covariance_substeps);
  EXPECT_LE(w.correction_substeps, bound.correction_substeps);
  EXPECT_LE(w.output_substeps, bound.output_substeps);
}

StepWork max_of(const StepWork& a, const StepWork& b) {
  StepWork m;
  m.horizon_steps = std::max(a.horizon_steps, b.horizon_steps);
  m.measurements = std::max(a.measurements, b.measurements);
  m.covariance_substeps = std::max(a.covariance_substeps, b.covariance_substeps);
  m.correction_substeps = std::max(a.correction_substeps, b.correction_substeps);
  m.output_substeps = std::max(a.output_substeps, b.output_substeps);
  return m;
}

TEST(VesselEkfResources, WorkPerStepOnTheVesselIsOneStepOfEachPart) {
  // Case 1 at 100 Hz with the standard sensors: after initialization every step moves the
  // horizon over one step, propagates the covariance once plus once per measurement time
  // inside it, carries the correction over the fusion_delay_s / 10 ms = 10 kept steps and
  // runs the output model one substep.
  RunConfig config;
  config.seed = 32;
  config.duration_s = 30.0;
  CaseOneRun sim(config);
  VesselEkf filter(VesselParams{}, EkfSettings{});
  filter.reset(0.0);
  StepWork most;
  long steps = 0, covariance = 0, measurements = 0;
  while (sim.advance(filter)) {
    if (filter.time_s() < 1.0) continue;
    const StepWork& w = filter.last_step_work();
    EXPECT_EQ(w.horizon_steps, 1);
    EXPECT_EQ(w.output_substeps, 1);
    EXPECT_LE(w.covariance_substeps, 1 + w.measurements);
    EXPECT_LE(w.correction_substeps, 10);
    most = max_of(most, w);
    ++steps;
    covariance += w.covariance_substeps;
    measurements += w.measurements;
  }
  std::printf("case 1, 100 Hz: per step at most %d measurements, %d covariance substeps, %d correction substeps;"
              " on average %.2f measurements, %.2f covariance substeps\n",
              most.measurements, most.covariance_substeps, most.correction_substeps,
              static_cast<double>(measurements) / steps, static_cast<double>(covariance) / steps);
  EXPECT_LE(most.measurements, 8);
}

TEST(VesselEkfResources, WorkPerStepStaysWithinItsBoundUnderAdversarialCalls) {
  // Bursts of steps far shorter than the fusion delay (the step buffer fills: the horizon is
  // forced), steps of max_step_s (the horizon moves over every kept step at once), bursts of
  // pushes filling the measurement buffer with times anywhere in [horizon, present + max_future],
  // and divergence-free noise: every step's work within work_bound(), the estimate sound.
  const EkfSettings settings;
  const StepWork bound = VesselEkf::work_bound(settings);
  EXPECT_EQ(bound.horizon_steps, 65);
  EXPECT_EQ(bound.covariance_substeps, 65 * 20 + 64);
  VesselEkf filter(VesselParams{}, settings);
  ASSERT_TRUE(filter.reset(0.0));
  std::mt19937_64 rng(33);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  State truth = State::Zero();
  truth << 2.0, 1.0, 0.0, 0.3, 0.8, 0.0, 0.0, 0.0;
  const auto push = [&](MeasurementKind kind, double t, double variance) {
    EkfVector s = EkfVector::Zero();
    s.head<kStateDim>() = truth;
    Measurement m;
    m.kind = kind;
    m.time_s = t;
    m.value = measurement_model(kind, s).value + std::sqrt(variance) * normal(rng);
    m.variance = variance;
    return filter.push(m);
  };
  StepWork most;
  int refused_full = 0;
  for (int k = 0; k < 4000; ++k) {
    const int phase = (k / 200) % 4;
    double dt = 0.01;
    if (phase == 1) dt = 1e-4 + 1e-4 * uni(rng);  // 64 steps span 13 ms at most: forced horizon
    if (phase == 2 && k % 7 == 0) dt = settings.max_step_s;
    if (phase == 3) dt = settings.max_step_s * (0.05 + 0.95 * uni(rng));
    const double lo = filter.horizon_time_s(), hi = filter.time_s() + settings.max_future_s;
    const int burst = (k % 5 == 0) ? 70 : 3;
    for (int i = 0; i < burst; ++i) {
      const auto kind = static_cast<MeasurementKind>(static_cast<int>(uni(rng) * 9.0) % 9);
      const double t = k < 5 ? filter.time_s() : lo + (hi - lo) * uni(rng);
      const double variance = kind == MeasurementKind::kPositionNorth || kind == MeasurementKind::kPositionEast
                                  ? 1e-2
                                  : 1e-3;
      refused_full += push(kind, t, variance) == PushStatus::kBufferFull ? 1 : 0;
    }
    ASSERT_NE(filter.step(dt, Input(10.0, 0.0, 0.0), Disturbance::Zero()), StepStatus::kDiverged) << k;
    expect_within(filter.last_step_work(), bound);
    most = max_of(most, filter.last_step_work());
  }
  std::printf("adversarial: at most %d horizon steps, %d measurements, %d covariance, %d correction, %d output substeps"
              " in one step (bounds %d, %d, %d, %d, %d)\n",
              most.horizon_steps, most.measurements, most.covariance_substeps, most.correction_substeps,
              most.output_substeps, bound.horizon_steps, bound.measurements, bound.covariance_substeps,
              bound.correction_substeps, bound.output_substeps);
  EXPECT_TRUE(filter.initialized());
  EXPECT_GT(filter.filter_counters().horizon_forced, 0u);
  EXPECT_GT(refused_full, 0);
  EXPECT_GE(most.horizon_steps, 60);
  EXPECT_EQ(most.measurements, 64);
}

}  // namespace
}  // namespace usv::est::test
