// VesselEkf's contract: refusals and their counters, initialization from the first fixes,
// delayed fusion at the measurement's own time (independent of its latency and arrival order,
// and equal to stepping to that time), the output predictor, divergence, and health.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <utility>

#include "estimation/process_model.hpp"
#include "estimation/vessel_ekf.hpp"
#include "model/vessel_model.hpp"

namespace usv::est {
namespace {

Measurement measurement(MeasurementKind kind, double time_s, double value, double variance) {
  Measurement m;
  m.kind = kind;
  m.time_s = time_s;
  m.value = value;
  m.variance = variance;
  return m;
}

/// The standard set's values at the true state chi (no noise), at time t_s.
void push_fixes(VesselEkf& ekf, const State& chi, double t_s) {
  const Eigen::Vector2d ground = earth_velocity_mps(chi);
  ekf.push(measurement(MeasurementKind::kPositionNorth, t_s, chi[kX], 1e-4));
  ekf.push(measurement(MeasurementKind::kPositionEast, t_s, chi[kY], 1e-4));
  ekf.push(measurement(MeasurementKind::kHeading, t_s, chi[kPsi], 3e-5));
  ekf.push(measurement(MeasurementKind::kAttitudeRoll, t_s, chi[kPhi], 1e-5));
  ekf.push(measurement(MeasurementKind::kRateOfTurn, t_s, chi[kR] * std::cos(chi[kPhi]), 1e-6));
  ekf.push(measurement(MeasurementKind::kRollRate, t_s, chi[kP], 1e-6));
  ekf.push(measurement(MeasurementKind::kSpeedOverGround, t_s, ground.norm(), 2.5e-3));
  ekf.push(measurement(MeasurementKind::kCourseOverGround, t_s, std::atan2(ground.y(), ground.x()), 1e-6));
}

State moving_state() {
  State chi = State::Zero();
  chi << 5.0, -3.0, 0.02, 0.6, 1.0, 0.1, 0.0, 0.05;
  return chi;
}

TEST(VesselEkf, RefusesEverythingBeforeItsClockStarts) {
  VesselEkf ekf(VesselParams{}, EkfSettings{});
  EXPECT_FALSE(ekf.started());
  EXPECT_EQ(ekf.push(measurement(MeasurementKind::kHeading, 0.0, 0.0, 1e-4)), PushStatus::kNotStarted);
  EXPECT_EQ(ekf.step(0.01, Input::Zero(), Disturbance::Zero()), StepStatus::kNotStarted);
  EXPECT_FALSE(ekf.reset(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(ekf.health().status, EstimatorHealth::kUninitialized);
  EkfSettings bad;
  bad.max_substep_s = 0.0;
  EXPECT_FALSE(VesselEkf::settings_valid(bad));
  VesselEkf refused(VesselParams{}, bad);
  EXPECT_FALSE(refused.reset(0.0));
  EXPECT_EQ(refused.step(0.01, Input::Zero(), Disturbance::Zero()), StepStatus::kNotStarted);
  bad = EkfSettings{};
  bad.sensor(MeasurementKind::kHeading).gate_nis = -1.0;
  EXPECT_FALSE(VesselEkf::settings_valid(bad));
  EXPECT_TRUE(VesselEkf::settings_valid(EkfSettings{}));
}

TEST(VesselEkf, RefusesInvalidOldAndFutureMeasurementsAndCountsThemPerKind) {
  VesselEkf ekf(VesselParams{}, EkfSettings{});
  ASSERT_TRUE(ekf.reset(10.0));
  for (int k = 0; k < 100; ++k) ASSERT_EQ(ekf.step(0.01, Input::Zero(), Disturbance::Zero()), StepStatus::kOk);
  EXPECT_NEAR(ekf.time_s(), 11.0, 1e-9);
  EXPECT_NEAR(ekf.horizon_time_s(), 10.9, 1e-9);  // fusion_delay_s = 0.1 behind
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto kind = MeasurementKind::kPositionNorth;
  EXPECT_EQ(ekf.push(measurement(kind, 10.85, 1.0, 1e-4)), PushStatus::kTooOld);
  EXPECT_EQ(ekf.push(measurement(kind, 11.25, 1.0, 1e-4)), PushStatus::kFromFuture);
  EXPECT_EQ(ekf.push(measurement(kind, 10.95, nan, 1e-4)), PushStatus::kInvalid);
  EXPECT_EQ(ekf.push(measurement(kind, nan, 1.0, 1e-4)), PushStatus::kInvalid);
  EXPECT_EQ(ekf.push(measurement(kind, 10.95, 1.0, 0.0)), PushStatus::kInvalid);
  EXPECT_EQ(ekf.push(measurement(kind, 10.95, 1.0, std::numeric_limits<double>::infinity())), PushStatus::kInvalid);
  EXPECT_EQ(ekf.push(measurement(static_cast<MeasurementKind>(12), 10.95, 1.0, 1e-4)), PushStatus::kInvalid);
  EXPECT_EQ(ekf.push(measurement(kind, 10.9, 1.0, 1e-4)), PushStatus::kAccepted);   // at the horizon
  EXPECT_EQ(ekf.push(measurement(kind, 11.2, 1.0, 1e-4)), PushStatus::kAccepted);   // max_future_s ahead
  EXPECT_EQ(ekf.counters(kind).refused_too_old, 1u);
  EXPECT_EQ(ekf.counters(kind).refused_future, 1u);
  EXPECT_EQ(ekf.counters(kind).refused_invalid, 4u);
  EXPECT_EQ(ekf.filter_counters().unknown_kind, 1u);
  EXPECT_EQ(ekf.buffered_measurements(), 2);
  for (int k = 0; k < VesselEkf::kMeasurementCapacity - 2; ++k) {
    ASSERT_EQ(ekf.push(measurement(kind, 11.0, 1.0, 1e-4)), PushStatus::kAccepted);
  }
  EXPECT_EQ(ekf.push(measurement(kind, 11.0, 1.0, 1e-4)), PushStatus::kBufferFull);
  EXPECT_EQ(ekf.counters(kind).refused_buffer_full, 1u);
}

TEST(VesselEkf, RefusesBadStepsAndNonFiniteInputs) {
  VesselEkf ekf(VesselParams{}, EkfSettings{});
  ASSERT_TRUE(ekf.reset(0.0));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ekf.step(0.0, Input::Zero(), Disturbance::Zero()), StepStatus::kBadStep);
  EXPECT_EQ(ekf.step(-0.01, Input::Zero(), Disturbance::Zero()), StepStatus::kBadStep);
  EXPECT_EQ(ekf.step(0.25, Input::Zero(), Disturbance::Zero()), StepStatus::kBadStep);  // max_step_s 0.2
  EXPECT_EQ(ekf.step(nan, Input::Zero(), Disturbance::Zero()), StepStatus::kBadStep);
  EXPECT_EQ(ekf.step(0.01, Input(nan, 0.0, 0.0), Disturbance::Zero()), StepStatus::kNotFiniteInput);
  EXPECT_EQ(ekf.step(0.01, Input::Zero(), Disturbance(0.0, 0.0, 0.0, nan)), StepStatus::kNotFiniteInput);
  EXPECT_EQ(ekf.filter_counters().steps_refused, 6u);
  EXPECT_EQ(ekf.time_s(), 0.0);
  EXPECT_EQ(ekf.step(0.2, Input::Zero(), Disturbance::Zero()), StepStatus::kOk);
}

TEST(VesselEkf, InitializesFromTheFirstFixesOfPositionAndHeading) {
  const State chi = moving_state();
  VesselEkf ekf(VesselParams{}, EkfSettings{});
  ASSERT_TRUE(ekf.reset(0.0));
  ekf.push(measurement(MeasurementKind::kPositionNorth, 0.005, chi[kX], 1e-4));
  ekf.push(measurement(MeasurementKind::kPositionEast, 0.005, chi[kY], 1e-4));
  for (int k = 0; k < 20; ++k) ekf.step(0.01, Input::Zero(), Disturbance::Zero());
  EXPECT_FALSE(ekf.initialized());  // no heading yet
  EXPECT_EQ(ekf.health().status, EstimatorHealth::kUninitialized);
  EXPECT_EQ(ekf.state(), State::Zero());
  const double t = ekf.time_s();
  const Eigen::Vector2d ground = earth_velocity_mps(chi);
  ekf.push(measurement(MeasurementKind::kAttitudeRoll, t, chi[kPhi], 1e-5));
  ekf.push(measurement(MeasurementKind::kSpeedOverGround, t, ground.norm(), 1e-4));
  ekf.push(measurement(MeasurementKind::kCourseOverGround, t, std::atan2(ground.y(), ground.x()), 1e-6));
  ekf.push(measurement(MeasurementKind::kRateOfTurn, t, chi[kR] * std::cos(chi[kPhi]), 1e-6));
  ekf.push(measurement(MeasurementKind::kHeading, t + 0.001, chi[kPsi], 1e-5));
  for (int k = 0; k < 9; ++k) ekf.step(0.01, Input::Zero(), Disturbance::Zero());
  EXPECT_FALSE(ekf.initialized());  // the horizon is not there yet
  ekf.step(0.01, Input::Zero(), Disturbance::Zero());
  ekf.step(0.01, Input::Zero(), Disturbance::Zero());
  ASSERT_TRUE(ekf.initialized());
  EXPECT_EQ(ekf.filter_counters().initializations, 1u);
  EXPECT_EQ(ekf.counters(MeasurementKind::kHeading).used_for_initialization, 1u);
  // The horizon state was initialized at the heading's time from the latest values of each kind:
  // u, v from SOG / COG seen from the hull, r from the rate of turn, and carried on by the model.
  const EkfVector& s = ekf.horizon_state();
  const double moved_s = ekf.horizon_time_s() - (t + 0.001);
  EXPECT_NEAR(s[kX], chi[kX], 0.02 + moved_s * 1.1);
  EXPECT_NEAR(s[kPsi], chi[kPsi], 1e-3);
  EXPECT_NEAR(s[kPhi], chi[kPhi], 1e-3);
  EXPECT_NEAR(s[kU], chi[kU], 0.05);
  EXPECT_NEAR(s[kV], chi[kV], 0.05);
  EXPECT_EQ(s[kBiasP], 0.0);
  // The rate taken from the gyro is correlated with the gyro's bias (P0).
  EXPECT_LT(ekf.horizon_covariance()(kR, kBiasR), 0.0);
}

TEST(VesselEkf, InitializesThePositionCorrelatedWithTheDeclaredWander) {
  // The first fix carries the receiver's wander w: e_x = w + n and e_w = -w, so P0 has
  // Var(e_x) = sigma0^2 + sigma_w^2 and Cov(e_x, e_w) = -sigma_w^2 (docs/estimation.md).
  EkfSettings settings;
  settings.process_noise.gnss_wander_sigma_m = 0.3;
  const State chi = moving_state();
  VesselEkf ekf(VesselParams{}, settings);
  ASSERT_TRUE(ekf.reset(0.0));
  ekf.push(measurement(MeasurementKind::kPositionNorth, 0.005, chi[kX], 1e-4));
  ekf.push(measurement(MeasurementKind::kPositionEast, 0.005, chi[kY], 1e-4));
  ekf.push(measurement(MeasurementKind::kHeading, 0.006, chi[kPsi], 1e-5));
  ekf.push(measurement(MeasurementKind::kRollRate, 0.006, chi[kP] + 0.002, 1e-6));
  for (int k = 0; k < 12 && !ekf.initialized(); ++k) ekf.step(0.01, Input::Zero(), Disturbance::Zero());
  ASSERT_TRUE(ekf.initialized());
  const EkfMatrix& p = ekf.horizon_covariance();
  const double w2 = 0.09;
  for (const auto& [pos, wander] : {std::pair{int{kX}, int{kGnssWanderX}}, std::pair{int{kY}, int{kGnssWanderY}}}) {
    EXPECT_NEAR(p(wander, wander), w2, 1e-6);
    EXPECT_NEAR(p(pos, wander), -w2, 1e-3);
    EXPECT_GT(p(pos, pos), w2);
    // The fix is x + w: its predicted variance is the white part only, not sigma_w^2 on top.
    const double fix_variance = p(pos, pos) + 2.0 * p(pos, wander) + p(wander, wander);
    EXPECT_NEAR(fix_variance, p(pos, pos) - w2, 1e-3);
  }
  // The wander is a consider state: never estimated.
  EXPECT_EQ(ekf.horizon_state()[kGnssWanderX], 0.0);
  // The gyro biases are the bias states (not the consider block at the tail).
  EXPECT_EQ(ekf.gyro_bias_radps(), ekf.horizon_state().segment<2>(kBiasP));
}

/// A filter initialized on moving_state() and stepped 1 s with exact fixes at 10 Hz.
VesselEkf running_filter() {
  VesselEkf ekf(VesselParams{}, EkfSettings{});
  ekf.reset(0.0);
  State chi = moving_state();
  const VesselParams params;
  const Input tau = Input(15.0, 0.0, 0.0);
  for (int k = 0; k < 100; ++k) {
    if (k % 10 == 0) push_fixes(ekf, chi, ekf.time_s());
    ekf.step(0.01, tau, Disturbance::Zero());
    chi = rk4_step(params, chi, tau, DisturbanceSource{}, 0.0, 0.01);
  }
  return ekf;
}

TEST(VesselEkf, FusesAMeasurementAtItsOwnTimeWhateverItsLatencyOrArrivalOrder) {
  // Two fixes of the same instant t_m and one of t_m + 0.02 s: pushed early and in order to one
  // filter, late (80 ms) and in reverse to the other. Once the horizon has passed them both
  // filters hold the same estimate, bit for bit.
  VesselEkf early = running_filter();
  VesselEkf late = early;
  const double t_m = early.time_s() + 0.003;
  const Measurement a = measurement(MeasurementKind::kPositionNorth, t_m, 5.9, 1e-4);
  const Measurement b = measurement(MeasurementKind::kHeading, t_m, 0.61, 1e-4);
  const Measurement c = measurement(MeasurementKind::kPositionEast, t_m + 0.02, -2.4, 1e-4);
  early.push(a);
  early.push(b);
  early.push(c);
  for (int k = 0; k < 20; ++k) {
    if (k == 8) {
      EXPECT_EQ(late.push(c), PushStatus::kAccepted);
      EXPECT_EQ(late.push(b), PushStatus::kAccepted);
      EXPECT_EQ(late.push(a), PushStatus::kAccepted);
    }
    early.step(0.01, Input(15.0, 0.0, 0.0), Disturbance::Zero());
    late.step(0.01, Input(15.0, 0.0, 0.0), Disturbance::Zero());
  }
  EXPECT_EQ(early.counters(MeasurementKind::kPositionNorth).fused, late.counters(MeasurementKind::kPositionNorth).fused);
  EXPECT_EQ(early.horizon_state(), late.horizon_state());
  EXPECT_EQ(early.horizon_covariance(), late.horizon_covariance());
  EXPECT_EQ(early.state(), late.state());
}

TEST(VesselEkf, SplittingAStepAtAMeasurementEqualsSteppingToIt) {
  // A fix 4 ms into a 10 ms step is fused after propagating exactly 4 ms: the same as a filter
  // stepped 4 ms and then 6 ms with the fix at the step boundary.
  VesselEkf split = running_filter();
  VesselEkf stepped = split;
  const double t0 = split.time_s();
  const Measurement fix = measurement(MeasurementKind::kPositionNorth, t0 + 0.004, 5.95, 1e-4);
  split.push(fix);
  stepped.push(fix);
  const Input tau(15.0, 0.0, 0.0);
  split.step(0.01, tau, Disturbance::Zero());
  stepped.step(0.004, tau, Disturbance::Zero());
  stepped.step(0.006, tau, Disturbance::Zero());
  for (int k = 0; k < 12; ++k) {
    split.step(0.01, tau, Disturbance::Zero());
    stepped.step(0.01, tau, Disturbance::Zero());
  }
  ASSERT_NEAR(split.horizon_time_s(), stepped.horizon_time_s(), 1e-12);
  EXPECT_LT((split.horizon_state() - stepped.horizon_state()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((split.horizon_covariance() - stepped.horizon_covariance()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(split.counters(MeasurementKind::kPositionNorth).fused,
            stepped.counters(MeasurementKind::kPositionNorth).fused);
}

TEST(VesselEkf, OutputPredictorIsTheModelRunFromTheHorizonToThePresent) {
  // The output at the present against the model run here from the horizon estimate over the
  // inputs of the steps since: equal up to the linearization of the carried corrections
  // (second order in the corrections: fixes 3 to 5 cm off the estimate at 20 Hz, with 1 cm
  // sigma, make corrections of centimetres and centimetres per second; 3e-5 m measured).
  VesselEkf ekf = running_filter();
  const VesselParams params;
  std::array<Input, 40> taus;
  std::array<Disturbance, 40> d_hats;
  double worst = 0.0;
  for (int k = 0; k < 40; ++k) {
    taus[static_cast<std::size_t>(k)] = Input(15.0 + 0.2 * k, 0.01 * (k % 3), 0.3 - 0.02 * k);
    d_hats[static_cast<std::size_t>(k)] = Disturbance(1.0, 0.5 - 0.01 * k, 0.0, 0.1);
    if (k % 5 == 0) {
      const State& now = ekf.state();
      ekf.push(measurement(MeasurementKind::kPositionNorth, ekf.time_s(), now[kX] + 0.03, 1e-4));
      ekf.push(measurement(MeasurementKind::kPositionEast, ekf.time_s(), now[kY] - 0.05, 1e-4));
    }
    ekf.step(0.01, taus[static_cast<std::size_t>(k)], d_hats[static_cast<std::size_t>(k)]);
    if (k >= 10) {
      State chi = ekf.horizon_state().head<kStateDim>();
      for (int j = k - 9; j <= k; ++j) {
        chi = propagate_mean(params, chi, taus[static_cast<std::size_t>(j)], d_hats[static_cast<std::size_t>(j)], 0.01);
      }
      worst = std::max(worst, (chi - ekf.state()).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_GT(ekf.counters(MeasurementKind::kPositionNorth).fused, 12u);
  EXPECT_LT(worst, 1e-4);
  // With nothing fused any more, the output at t is what the horizon holds once it reaches t
  // (up to what is left of the linearization residuals: 1.3e-7 m measured).
  for (int k = 0; k < 20; ++k) ekf.step(0.01, Input(15.0, 0.0, 0.3), Disturbance(1.0, 0.5, 0.0, 0.1));
  const State present = ekf.state();
  const double t = ekf.time_s();
  for (int k = 0; k < 10; ++k) ekf.step(0.01, Input(20.0, 0.0, -0.3), Disturbance(1.0, 0.5, 0.0, 0.1));
  ASSERT_NEAR(ekf.horizon_time_s(), t, 1e-9);
  EXPECT_LT((State(ekf.horizon_state().head<kStateDim>()) - present).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(VesselEkf, HeldNoiseStartsWithTheDeadReckoningAndOutlastsItByHeldNoiseAfter) {
  // Only heading, roll and the gyros for 2 s (no position, SOG or COG): dead reckoning from
  // dead_reckoning_after_s after the last fix (at the horizon); the held model with it. The
  // fixes resume: dead reckoning ends at once, the held model held_noise_after_s (5 s) later.
  VesselEkf ekf = running_filter();
  State chi = moving_state();
  const VesselParams params;
  const Input tau = Input(15.0, 0.0, 0.0);
  EXPECT_FALSE(ekf.process_noise_held());
  double dead_from = -1.0, held_from = -1.0, dead_until = -1.0, held_until = -1.0;
  for (int k = 0; k < 1000; ++k) {
    const double t = ekf.time_s();
    const bool gnss = !(k >= 10 && k < 210);
    if (k % 10 == 0) {
      if (gnss) {
        push_fixes(ekf, chi, t);
      } else {
        ekf.push(measurement(MeasurementKind::kHeading, t, chi[kPsi], 3e-5));
        ekf.push(measurement(MeasurementKind::kAttitudeRoll, t, chi[kPhi], 1e-5));
      }
    }
    ekf.step(0.01, tau, Disturbance::Zero());
    chi = rk4_step(params, chi, tau, DisturbanceSource{}, 0.0, 0.01);
    const bool dead = ekf.health().dead_reckoning;
    if (dead && dead_from < 0.0) dead_from = ekf.horizon_time_s();
    if (ekf.process_noise_held() && held_from < 0.0) held_from = ekf.horizon_time_s();
    if (dead_from > 0.0 && !dead && dead_until < 0.0) dead_until = ekf.horizon_time_s();
    if (held_from > 0.0 && !ekf.process_noise_held() && held_until < 0.0) held_until = ekf.horizon_time_s();
  }
  // The last fixes before the gap are those of k = 0 (t = 1.0 s, fused at the horizon).
  EXPECT_NEAR(dead_from, 1.0 + 0.5 + 0.01, 0.011);
  EXPECT_NEAR(held_from, dead_from, 1e-9);
  // The first fixes after it are those of k = 210 (t = 3.1 s).
  EXPECT_NEAR(dead_until, 3.1, 0.011);
  EXPECT_NEAR(held_until, 3.1 + 5.0, 0.011);
}

TEST(VesselEkf, DropsADivergedEstimateAndInitializesAgain) {
  VesselEkf ekf = running_filter();
  ASSERT_TRUE(ekf.initialized());
  // A finite but absurd disturbance estimate overflows the velocities.
  StepStatus status = StepStatus::kOk;
  for (int k = 0; k < 20 && status == StepStatus::kOk; ++k) status = ekf.step(0.01, Input::Zero(), Disturbance(1e308, 0, 0, 0));
  EXPECT_EQ(status, StepStatus::kDiverged);
  EXPECT_FALSE(ekf.initialized());
  EXPECT_EQ(ekf.filter_counters().divergence_resets, 1u);
  EXPECT_EQ(ekf.health().status, EstimatorHealth::kUninitialized);
  push_fixes(ekf, moving_state(), ekf.time_s());
  for (int k = 0; k < 12; ++k) ekf.step(0.01, Input::Zero(), Disturbance::Zero());
  EXPECT_TRUE(ekf.initialized());
  EXPECT_EQ(ekf.filter_counters().initializations, 2u);
  EXPECT_TRUE(ekf.horizon_state().allFinite());
}

TEST(EstimatorHealth, PositionSigmaIsTheLargerEigenvalueOfThePositionBlock) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    EkfMatrix p = EkfMatrix::Identity();
    Eigen::Matrix2d block;
    const double a = 1.0 + uni(rng), c = 1.0 + uni(rng), b = 0.9 * uni(rng) * std::sqrt(a * c);
    block << a, b, b, c;
    p.topLeftCorner<2, 2>() = block;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(block);
    EXPECT_NEAR(position_sigma_m(p), std::sqrt(solver.eigenvalues().maxCoeff()), 1e-12);
  }
}

TEST(EstimatorHealth, IsDecidedBySigmaLimitThenRequiredTimeouts) {
  EkfSettings settings;
  std::array<double, kMeasurementKindCount> last{};
  last.fill(100.0);
  EkfMatrix p = 1e-4 * EkfMatrix::Identity();
  EXPECT_EQ(assess_health(false, p, last, 100.0, settings).status, EstimatorHealth::kUninitialized);
  EstimatorHealthReport r = assess_health(true, p, last, 100.5, settings);
  EXPECT_EQ(r.status, EstimatorHealth::kHealthy);
  EXPECT_TRUE(r.usable());
  EXPECT_NEAR(r.position_sigma_m, 0.01, 1e-12);
  EXPECT_NEAR(r.oldest_required_age_s, 0.5, 1e-12);
  // The heading (required, 2 s) goes stale; attitude yaw (not required) does not count.
  last[static_cast<std::size_t>(kind_index(MeasurementKind::kHeading))] = 98.0;
  last[static_cast<std::size_t>(kind_index(MeasurementKind::kAttitudeYaw))] = 0.0;
  r = assess_health(true, p, last, 100.5, settings);
  EXPECT_EQ(r.status, EstimatorHealth::kSensorStale);
  EXPECT_EQ(r.stale_kinds, 1u << kind_index(MeasurementKind::kHeading));
  EXPECT_NEAR(r.oldest_required_age_s, 2.5, 1e-12);
  // A position sigma above the limit decides first.
  p(kX, kX) = 0.6 * 0.6;
  r = assess_health(true, p, last, 100.5, settings);
  EXPECT_EQ(r.status, EstimatorHealth::kPositionUncertain);
  EXPECT_EQ(r.stale_kinds, 1u << kind_index(MeasurementKind::kHeading));
  p(kX, kX) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(assess_health(true, p, last, 100.5, settings).status, EstimatorHealth::kPositionUncertain);
}

}  // namespace
}  // namespace usv::est
