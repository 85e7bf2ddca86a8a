#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "model/vessel_model.hpp"
#include "observer/disturbance_observer.hpp"

namespace usv {
namespace {

struct ConstantDisturbance {
  Disturbance d;
};

TEST(DisturbanceObserver, ConvergesToAConstantDisturbanceInFiniteTime) {
  const VesselParams params;
  ConstantDisturbance truth{Disturbance(3.0, -2.0, 0.4, 1.5)};
  DisturbanceSource source;
  source.context = &truth;
  source.evaluate = [](const void* c, double) { return static_cast<const ConstantDisturbance*>(c)->d; };
  State chi = State::Zero();
  chi[kU] = 1.0;
  // Start at the roll equilibrium under d_p: the roll mode is almost undamped, and a lasting
  // 5.8 rad/s oscillation would leave a discretization error of ~1e-4 N m in the roll channel.
  chi[kPhi] = std::asin(truth.d[kDp] / -params.roll_restoring_nm());
  const Input tau(20.0, 0.0, 0.5);
  DisturbanceObserver observer(params, ObserverGains{});
  observer.reset(chi);
  const double dt = 0.01;
  double t = 0.0;
  for (int k = 0; k < 6000; ++k) {  // 60 s
    chi = rk4_step(params, chi, tau, source, t, dt);
    observer.update(chi, tau, dt);
    t += dt;
  }
  EXPECT_LT((observer.estimate() - truth.d).cwiseAbs().maxCoeff(), 1e-6) << observer.estimate().transpose();
}

TEST(DisturbanceObserver, ReportsNoDisturbanceWhenThereIsNone) {
  // The restoring roll moment is part of the model, so a rolled vessel is no disturbance.
  const VesselParams params;
  State chi = State::Zero();
  chi[kPhi] = 0.2;
  chi[kU] = 0.8;
  DisturbanceObserver observer(params, ObserverGains{});
  observer.reset(chi);
  double t = 0.0;
  for (int k = 0; k < 2000; ++k) {
    chi = rk4_step(params, chi, Input(10.0, 0.0, 0.0), DisturbanceSource{}, t, 0.01);
    observer.update(chi, Input(10.0, 0.0, 0.0), 0.01);
    t += 0.01;
  }
  EXPECT_LT(observer.estimate().cwiseAbs().maxCoeff(), 1e-3) << observer.estimate().transpose();
}

TEST(DisturbanceObserver, RejectsNonFiniteMeasurements) {
  const VesselParams params;
  DisturbanceObserver observer(params, ObserverGains{});
  observer.reset(State::Zero());
  State bad = State::Zero();
  bad[kV] = std::numeric_limits<double>::quiet_NaN();
  observer.update(bad, Input::Zero(), 0.01);
  EXPECT_EQ(observer.rejected_updates(), 1);
  EXPECT_TRUE(observer.estimate().allFinite());
}

TEST(DisturbanceObserver, RejectsNonFiniteInputsAndNonPositiveSteps) {
  // A rejected update changes nothing: the estimate is held exactly and the next good update
  // continues as if the bad one had not happened.
  const VesselParams params;
  DisturbanceObserver observer(params, ObserverGains{});
  DisturbanceObserver reference(params, ObserverGains{});
  State chi = State::Zero();
  chi[kU] = 0.8;
  observer.reset(chi);
  reference.reset(chi);
  const Input tau(12.0, 0.5, -1.0);
  for (int k = 0; k < 20; ++k) {
    chi[kU] += 0.001;
    observer.update(chi, tau, 0.1);
    reference.update(chi, tau, 0.1);
  }
  const Disturbance held = observer.estimate();
  Input bad_tau = tau;
  bad_tau[1] = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(observer.update(chi, bad_tau, 0.1), held);
  EXPECT_EQ(observer.update(chi, tau, 0.0), held);
  EXPECT_EQ(observer.update(chi, tau, -0.1), held);
  EXPECT_EQ(observer.update(chi, tau, nan), held);
  EXPECT_EQ(observer.rejected_updates(), 4);
  EXPECT_EQ(reference.rejected_updates(), 0);
  chi[kU] += 0.001;
  EXPECT_EQ(observer.update(chi, tau, 0.1), reference.update(chi, tau, 0.1));
}

}  // namespace
}  // namespace usv

namespace usv {
namespace {

TEST(DisturbanceObserver, HoldKeepsTheEstimateAndResumesWithoutAJump) {
  // Converged on a constant disturbance, held for 5 s while the "velocities" are the model's
  // prediction under d_hat with a wrong starting value (what a dead-reckoning estimator hands
  // over), then updated on the truth again: d_hat is exactly held, and the first update after
  // the hold moves it no more than an update of the converged observer does.
  const VesselParams params;
  ConstantDisturbance truth{Disturbance(3.0, -2.0, 0.4, 1.5)};
  DisturbanceSource source;
  source.context = &truth;
  source.evaluate = [](const void* c, double) { return static_cast<const ConstantDisturbance*>(c)->d; };
  State chi = State::Zero();
  chi[kU] = 1.0;
  chi[kPhi] = std::asin(truth.d[kDp] / -params.roll_restoring_nm());
  const Input tau(20.0, 0.0, 0.5);
  DisturbanceObserver observer(params, ObserverGains{});
  observer.reset(chi);
  const double dt = 0.01;
  for (int k = 0; k < 6000; ++k) {
    chi = rk4_step(params, chi, tau, source, k * dt, dt);
    observer.update(chi, tau, dt);
  }
  const Disturbance held = observer.estimate();
  ASSERT_LT((held - truth.d).cwiseAbs().maxCoeff(), 1e-5);
  State predicted = chi;
  predicted[kV] += 0.05;  // the dead-reckoned velocity is off
  for (int k = 0; k < 500; ++k) {
    chi = rk4_step(params, chi, tau, source, 60.0 + k * dt, dt);
    predicted = rk4_step(params, predicted, tau, DisturbanceSource{}, 0.0, dt);
    observer.hold(predicted);
    ASSERT_EQ(observer.estimate(), held) << k;
  }
  observer.hold(chi);  // the velocities are measured again
  chi = rk4_step(params, chi, tau, source, 65.0, dt);
  observer.update(chi, tau, dt);
  EXPECT_LT((observer.estimate() - truth.d).cwiseAbs().maxCoeff(), 1e-4) << observer.estimate().transpose();
  State bad = chi;
  bad[kU] = std::numeric_limits<double>::quiet_NaN();
  const int rejected = observer.rejected_updates();
  observer.hold(bad);
  EXPECT_EQ(observer.rejected_updates(), rejected + 1);
}

}  // namespace
}  // namespace usv
