#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "formation/formation_geometry.hpp"
#include "formation/leader_path.hpp"
#include "metrics.hpp"
#include "simulation.hpp"

namespace usv::sim {
namespace {

std::vector<double> times(int n, double h) {
  std::vector<double> t(n);
  for (int k = 0; k < n; ++k) t[k] = k * h;
  return t;
}

/// A signed one-dimensional error e[k] as the error vector (e[k], 0): |e_vec| = |e|.
std::vector<Eigen::Vector2d> error_along_x(const std::vector<double>& e) {
  std::vector<Eigen::Vector2d> v;
  for (double x : e) v.emplace_back(x, 0.0);
  return v;
}

/// e_vec(t) = direction * amplitude * exp(-zeta w t) cos(w t) at t = k h, k = 0 .. n - 1.
std::vector<Eigen::Vector2d> damped_oscillation_error(const Eigen::Vector2d& direction, double amplitude_m,
                                                      double zeta, double w_radps, double h_s, int n) {
  std::vector<Eigen::Vector2d> v;
  for (int k = 0; k < n; ++k) {
    const double t = k * h_s;
    v.push_back(direction * amplitude_m * std::exp(-zeta * w_radps * t) * std::cos(w_radps * t));
  }
  return v;
}

/// The depth of exp(-zeta w t) cos(w t)'s first negative peak: at w t = pi - atan(zeta), where
/// zeta cos + sin = 0, the value -exp(-zeta (pi - atan zeta)) / sqrt(1 + zeta^2).
double first_negative_peak(double zeta) {
  return std::exp(-zeta * (std::numbers::pi - std::atan(zeta))) / std::sqrt(1.0 + zeta * zeta);
}

TEST(Metrics, ExponentialDecayHasKnownConvergenceTimeAndMeans) {
  // e(t) = 4 exp(-t / 2) crosses 0.5 at t = 2 ln 8 = 4.1589 s; first sample below: 4.2 s.
  const auto t = times(1001, 0.1);
  std::vector<double> e;
  for (double tk : t) e.push_back(4.0 * std::exp(-tk / 2.0));
  const VesselMetrics m = compute_metrics(t, error_along_x(e), 0.5);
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
  ASSERT_TRUE(m.overshoot_m.has_value());
  EXPECT_EQ(*m.overshoot_m, 0.0);  // a monotone approach never passes its target
  EXPECT_DOUBLE_EQ(m.max_error_m, 4.0);
}

TEST(Metrics, ConvergenceIsTheLastEntryIntoTheBand) {
  const auto t = times(11, 1.0);
  // Signed along the approach: the vessel passes its target at t = 2 (0.3 beyond it), comes back
  // to the side it came from (0.9 at t = 3, no overshoot) and settles.
  const std::vector<double> e = {2.0, 0.4, -0.3, 0.9, 0.2, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1};
  const VesselMetrics m = compute_metrics(t, error_along_x(e), 0.5);
  ASSERT_TRUE(m.converged);
  EXPECT_DOUBLE_EQ(*m.convergence_s, 4.0);
  EXPECT_NEAR(m.msse_m, (0.2 + 6 * 0.1) / 7.0, 1e-12);
  ASSERT_TRUE(m.overshoot_m.has_value());
  EXPECT_DOUBLE_EQ(*m.overshoot_m, 0.3);  // the first excursion beyond the target
}

TEST(Metrics, NeverConvergedUsesTheLastQuarter) {
  const auto t = times(8, 1.0);
  const std::vector<double> e = {1, 1, 1, 1, 1, 1, 2, 4};
  const VesselMetrics m = compute_metrics(t, error_along_x(e), 0.5);
  EXPECT_FALSE(m.converged);
  EXPECT_FALSE(m.convergence_s.has_value());
  ASSERT_TRUE(m.overshoot_m.has_value());
  EXPECT_EQ(*m.overshoot_m, 0.0);  // never half-way to its target: it has not reached it
  EXPECT_DOUBLE_EQ(m.msse_m, 3.0);
}

TEST(Metrics, InsideTheBandFromTheStart) {
  const auto t = times(5, 0.5);
  // The error grows to 0.3 first: the approach starts there and passes the target by 0.1 at the end.
  const std::vector<double> e = {0.1, 0.2, 0.3, 0.2, -0.1};
  const VesselMetrics m = compute_metrics(t, error_along_x(e), 0.5);
  ASSERT_TRUE(m.converged);
  EXPECT_DOUBLE_EQ(*m.convergence_s, 0.0);
  EXPECT_NEAR(m.msse_m, 0.18, 1e-12);
  ASSERT_TRUE(m.overshoot_m.has_value());
  EXPECT_DOUBLE_EQ(*m.overshoot_m, 0.1);
}

TEST(Metrics, BandIsConfigurable) {
  const auto t = times(4, 1.0);
  const std::vector<double> e = {3.0, 0.8, 0.7, 0.6};
  EXPECT_FALSE(compute_metrics(t, error_along_x(e), 0.5).converged);
  const VesselMetrics wide = compute_metrics(t, error_along_x(e), 1.0);
  ASSERT_TRUE(wide.converged);
  EXPECT_DOUBLE_EQ(*wide.convergence_s, 1.0);
}

TEST(Metrics, MonotoneApproachHasNoOvershoot) {
  // Straight in from (3, 4) m, and one that stops short at 10 % of the way.
  std::vector<Eigen::Vector2d> in, short_of_it;
  for (int k = 0; k < 2000; ++k) {
    const double decay = std::exp(-0.01 * k);
    in.push_back(Eigen::Vector2d(3.0, 4.0) * decay);
    short_of_it.push_back(Eigen::Vector2d(3.0, 4.0) * (0.1 + 0.9 * decay));
  }
  EXPECT_EQ(*approach_overshoot_m(in), 0.0);
  EXPECT_EQ(*approach_overshoot_m(short_of_it), 0.0);
}

TEST(Metrics, DampedOscillationOvershootIsTheFirstNegativePeak) {
  // e_vec = a A exp(-zeta w t) cos(w t), sampled every millisecond over 60 s; the later peaks are
  // smaller, so the first is also the largest beyond the target.
  const Eigen::Vector2d a = Eigen::Vector2d(0.6, -0.8);
  for (double zeta : {0.05, 0.2, 0.5, 1.0}) {
    const double amplitude_m = 5.0;
    const auto e = damped_oscillation_error(a, amplitude_m, zeta, 1.3, 1e-3, 60001);
    const double expected = amplitude_m * first_negative_peak(zeta);
    const std::optional<double> overshoot = approach_overshoot_m(e);
    ASSERT_TRUE(overshoot.has_value());
    EXPECT_NEAR(*overshoot, expected, 1e-3 * expected) << "zeta " << zeta;
  }
}

TEST(Metrics, CurvedApproachThatNeverPassesHasNoOvershoot) {
  // e_vec = 4 exp(-t / 3) (cos theta, sin theta), theta turning from 0 to 60 degrees: it curves
  // in but stays on the side it came from.
  std::vector<Eigen::Vector2d> e;
  for (int k = 0; k < 30000; ++k) {
    const double t = k * 1e-3;
    const double theta = (std::numbers::pi / 3.0) * (1.0 - std::exp(-t));
    e.push_back(4.0 * std::exp(-t / 3.0) * Eigen::Vector2d(std::cos(theta), std::sin(theta)));
  }
  EXPECT_EQ(*approach_overshoot_m(e), 0.0);
}

TEST(Metrics, OvershootDoesNotDependOnTheBand) {
  const int n = 30001;
  const auto t = times(n, 1e-3);
  const auto e = damped_oscillation_error(Eigen::Vector2d(1.0, 0.0), 2.0, 0.3, 1.0, 1e-3, n);
  const VesselMetrics narrow = compute_metrics(t, e, 0.3);
  const VesselMetrics wide = compute_metrics(t, e, 0.5);
  ASSERT_TRUE(narrow.overshoot_m.has_value());
  ASSERT_TRUE(wide.overshoot_m.has_value());
  EXPECT_GT(*narrow.convergence_s, *wide.convergence_s);  // the band does move the convergence time
  EXPECT_EQ(*narrow.overshoot_m, *wide.overshoot_m);
  EXPECT_NEAR(*wide.overshoot_m, 2.0 * first_negative_peak(0.3), 2e-3 * first_negative_peak(0.3));
}

TEST(Metrics, ApproachStartsAtTheLastPeakBeforeHalfWay) {
  // A turnaround: from (4, -2) the error first swings round to (-4, -4) (crossing the line through
  // the target square to the first error, 3 m from the target), then the vessel comes in from
  // there and overshoots as a damped oscillation. Only that approach counts.
  const double h = 1e-3;
  const Eigen::Vector2d from(4.0, -2.0), swung(-4.0, -4.0);
  std::vector<Eigen::Vector2d> e;
  for (int k = 0; k <= 2000; ++k) e.push_back(from + (k / 2000.0) * (swung - from));
  const auto in = damped_oscillation_error(swung.normalized(), swung.norm(), 0.3, 1.0, h, 40000);
  e.insert(e.end(), in.begin() + 1, in.end());
  const double expected = swung.norm() * first_negative_peak(0.3);
  EXPECT_NEAR(*approach_overshoot_m(e), expected, 1e-3 * expected);
}

TEST(Metrics, OnlyTheFirstExcursionBeyondTheTargetCounts) {
  // The damped oscillation, then at t = 40 s a 3 m excursion beyond the target (a disturbance, not
  // the approach overshooting).
  const double h = 1e-3;
  auto e = damped_oscillation_error(Eigen::Vector2d(0.0, 1.0), 2.0, 0.3, 1.0, h, 60001);
  for (std::size_t k = 0; k < e.size(); ++k) {
    const double t = static_cast<double>(k) * h;
    e[k].y() -= 3.0 * std::exp(-(t - 40.0) * (t - 40.0));
  }
  const double expected = 2.0 * first_negative_peak(0.3);
  EXPECT_NEAR(*approach_overshoot_m(e), expected, 1e-3 * expected);
}

TEST(Metrics, OvershootAtTheTargetAndWithoutSamples) {
  EXPECT_FALSE(approach_overshoot_m({}).has_value());
  // Starting on the target there is no approach to pass it in.
  EXPECT_EQ(*approach_overshoot_m({Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.2, 0.0), Eigen::Vector2d(-0.1, 0.0)}),
            0.0);
  EXPECT_EQ(*approach_overshoot_m({Eigen::Vector2d(1.0, 1.0)}), 0.0);
}

TEST(Metrics, RecorderTakesTheErrorInTheReferencesFrame) {
  // Case 2's circle: the leader exactly on its path, heading along it; follower 1 comes in to
  // 0.2 m behind its slot along the leader's axis (3 exp(-t / 5) + 0.2), follower 2 on its slot.
  // Held in the turning formation's frame, that error never passes the slot: no overshoot. In the
  // earth frame it would have turned by more than 90 degrees after 39 s and crossed it.
  const Scenario s = *paper_case(2);
  RunRecorder recorder(s, "test", false, 1);
  std::array<State, kMaxVessels> states = filled<State, kMaxVessels>(State::Zero());
  const auto zero_inputs = filled<Input, kMaxVessels>(Input::Zero());
  const auto zero_estimates = filled<Disturbance, kMaxVessels>(Disturbance::Zero());
  const long steps = std::lround(s.duration_s / s.period_s);
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * s.period_s;
    const PathKinematics path = evaluate_path(s.leader_path, t);
    const double psi = std::atan2(path.vel_mps.y(), path.vel_mps.x());
    states[0] = state_at_rest(path.pos_m.x(), path.pos_m.y(), psi);
    const Eigen::Vector2d lag(-(3.0 * std::exp(-t / 5.0) + 0.2), 0.0);
    for (int j = 0; j < 2; ++j) {
      const Eigen::Vector2d slot = path.pos_m + rotation(psi) * s.offset_at(j, t);
      const Eigen::Vector2d at = j == 0 ? Eigen::Vector2d(slot + rotation(psi) * lag) : slot;
      states[static_cast<std::size_t>(j) + 1] = state_at_rest(at.x(), at.y(), psi);
    }
    ASSERT_FALSE(recorder.record(t, states, states, zero_inputs, zero_estimates, Disturbance::Zero()));
  }
  const RunResult run = recorder.finish("", {});
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(run.metrics[static_cast<std::size_t>(i)].overshoot_m.has_value()) << kVesselNames[i];
    EXPECT_EQ(*run.metrics[static_cast<std::size_t>(i)].overshoot_m, 0.0) << kVesselNames[i];
  }
  EXPECT_NEAR(run.metrics[1].final_error_m, 0.2, 1e-9);
}

}  // namespace
}  // namespace usv::sim
