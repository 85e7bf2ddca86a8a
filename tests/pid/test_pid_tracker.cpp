// PidTracker (Method 2, control/pid): reset() clears the integrators, and the output respects
// the input limits. The closed-loop runs are in tests/sim/test_pid_runs.cpp.
#include <gtest/gtest.h>

#include "formation/desired_state.hpp"
#include "formation/input_limits.hpp"
#include "pid/pid_tracker.hpp"

namespace usv {
namespace {

DesiredState desired_on_a_line() {
  const VesselParams params;
  DesiredStateGenerator gen(params);
  PathKinematics path;
  path.pos_m = Eigen::Vector2d(10.0, 5.0);
  path.vel_mps = Eigen::Vector2d(0.8, 0.3);
  return gen.reset(path, Disturbance::Zero(), 0.3);
}

TEST(PidTracker, ResetMakesItBehaveLikeAFreshTracker) {
  const VesselParams params;
  const PidGains gains;
  const InputLimits limits;
  const DesiredState desired = desired_on_a_line();
  // A vessel 3 m off its desired point with a heading and roll error: every integrator moves.
  State chi = desired.chi;
  chi[kX] -= 2.0;
  chi[kY] += 2.0;
  chi[kPsi] += 0.2;
  chi[kPhi] = 0.05;
  PidTracker used(params, gains, limits, 0.1);
  Input tau = desired.tau;
  for (int k = 0; k < 100; ++k) {
    const Input tau_prev = tau;
    tau = used.step(chi, tau_prev, desired);
    ASSERT_TRUE(within_input_limits(limits, tau, tau_prev, 1e-12)) << k;
  }
  PidTracker fresh(params, gains, limits, 0.1);
  const Input from_fresh = fresh.step(chi, tau, desired);
  PidTracker copy = used;
  const Input with_integrals = copy.step(chi, tau, desired);
  // The accumulated integrals change the command (so the comparison below can fail) ...
  EXPECT_GT((with_integrals - from_fresh).lpNorm<Eigen::Infinity>(), 1e-6);
  // ... and after reset() the command is exactly that of a fresh tracker.
  used.reset();
  const Input after_reset = used.step(chi, tau, desired);
  EXPECT_EQ(after_reset, from_fresh);
}


TEST(PidTracker, IntegratorFreezesOnlyWhenItsErrorPushesFurtherIntoTheClip) {
  // A vessel 0.2 m/s slower than desired on its desired point: the surge error is positive.
  const VesselParams params;
  PidGains gains;  // fixed here so that the commands below stay clear of the 15-35 N window's edges
  gains.surge_kp_ps = 0.6;
  gains.surge_ki_ps2 = 0.8;
  const InputLimits limits;
  const DesiredState desired = desired_on_a_line();
  State chi = desired.chi;
  chi[kU] -= 0.2;
  // From 25 N the next command may be 15-35 N: inside every bound for the commands compared below.
  const Input unclipped_prev(25.0, desired.tau[kTauP], desired.tau[kTauR]);
  PidTracker fresh(params, gains, limits, 0.1);
  const Input reference = PidTracker(fresh).step(chi, unclipped_prev, desired);
  ASSERT_TRUE(within_input_limits(limits, reference, unclipped_prev, 0.0));

  // Held from above by the increment bound (previous input 0 N, command ~ 20 N): the positive
  // error would push further up, so the integral stays; the next free command is a fresh one's.
  PidTracker held_low(params, gains, limits, 0.1);
  for (int k = 0; k < 50; ++k) {
    const Input tau = held_low.step(chi, Input(0.0, desired.tau[kTauP], desired.tau[kTauR]), desired);
    ASSERT_NEAR(tau[kTauU], limits.dtau_max[kTauU], 1e-12) << k;
  }
  EXPECT_NEAR(held_low.step(chi, unclipped_prev, desired)[kTauU], reference[kTauU], 1e-9);

  // Held from below (previous input 50 N): the positive error pulls the command back up, so it
  // integrates; the integral then raises the free command above a fresh tracker's.
  PidTracker held_high(params, gains, limits, 0.1);
  for (int k = 0; k < 20; ++k) {
    const Input tau = held_high.step(chi, Input(50.0, desired.tau[kTauP], desired.tau[kTauR]), desired);
    ASSERT_NEAR(tau[kTauU], 50.0 - limits.dtau_max[kTauU], 1e-12) << k;
  }
  // 20 steps of 0.1 s at 0.2 m/s: integral 0.4 m, times ki m11.
  EXPECT_NEAR(held_high.step(chi, unclipped_prev, desired)[kTauU] - reference[kTauU],
              gains.surge_ki_ps2 * params.m11() * 0.4, 1e-6);
}

}  // namespace
}  // namespace usv
