#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "model/vessel_model.hpp"

namespace usv {
namespace {

State random_state(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  State chi;
  // Keep |u|, |v|, |p|, |r| away from 0 where |.| has a kink, as finite differences need.
  const auto away_from_zero = [&](double scale) {
    const double x = uni(rng);
    return scale * (x >= 0 ? 0.05 + x : -0.05 + x);
  };
  chi << 20 * uni(rng), 20 * uni(rng), 0.5 * uni(rng), 3.0 * uni(rng), away_from_zero(2.0), away_from_zero(0.5),
      away_from_zero(1.0), away_from_zero(0.5);
  return chi;
}

double relative_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / std::max(1.0, b.norm());
}

TEST(VesselModel, StateJacobianMatchesCentralDifferences) {
  const VesselParams params;
  std::mt19937_64 rng(42);
  for (int trial = 0; trial < 200; ++trial) {
    const State chi = random_state(rng);
    const Input tau(10.0, 0.5, -1.0);
    const Disturbance d(1.0, -0.5, 0.1, 0.3);
    StateJacobian numeric;
    for (int j = 0; j < kStateDim; ++j) {
      const double step = 1e-6 * std::max(1.0, std::abs(chi[j]));
      State plus = chi;
      State minus = chi;
      plus[j] += step;
      minus[j] -= step;
      numeric.col(j) = (vessel_dynamics(params, plus, tau, d) - vessel_dynamics(params, minus, tau, d)) / (2 * step);
    }
    EXPECT_LT(relative_error(vessel_state_jacobian(params, chi), numeric), 1e-6) << "trial " << trial;
  }
}

TEST(VesselModel, InputJacobianMatchesCentralDifferences) {
  const VesselParams params;
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const State chi = random_state(rng);
    const Input tau(20.0, -1.0, 2.0);
    InputJacobian numeric;
    for (int j = 0; j < kInputDim; ++j) {
      Input plus = tau;
      Input minus = tau;
      plus[j] += 1e-5;
      minus[j] -= 1e-5;
      numeric.col(j) = (vessel_dynamics(params, chi, plus, Disturbance::Zero()) -
                        vessel_dynamics(params, chi, minus, Disturbance::Zero())) /
                       2e-5;
    }
    EXPECT_LT(relative_error(vessel_input_jacobian(params), numeric), 1e-6);
  }
}

TEST(VesselModel, InertiaTermsIncludeAddedMass) {
  const VesselParams p;
  EXPECT_DOUBLE_EQ(p.m11(), 30.48 + 0.93);
  EXPECT_DOUBLE_EQ(p.m22(), 30.48 + 35.3);
  EXPECT_DOUBLE_EQ(p.m33(), 0.177 + 0.00141);
  EXPECT_DOUBLE_EQ(p.m44(), 3.45 + 4.88);
  EXPECT_LT(p.roll_restoring_nm(), 0.0);
}

TEST(VesselModel, RollRestoringMomentGivesTheDocumentedNaturalPeriod) {
  const VesselParams p;
  const double omega = std::sqrt(-p.roll_restoring_nm() / p.m33());
  EXPECT_NEAR(omega, 5.8, 0.05);
}

TEST(Rk4, SurgeDecayWithLinearDampingMatchesClosedForm) {
  VesselParams p;
  p.x_uu_kgpm = 0.0;  // u' = -X_u u / m11 exactly when v = r = 0
  State chi = State::Zero();
  chi[kU] = 1.5;
  const double dt = 0.01;
  double t = 0.0;
  for (int k = 0; k < 1000; ++k) {
    chi = rk4_step(p, chi, Input::Zero(), DisturbanceSource{}, t, dt);
    t += dt;
  }
  const double rate = p.x_u_kgps / p.m11();
  EXPECT_NEAR(chi[kU], 1.5 * std::exp(-rate * t), 1e-10);
  // x = u0 / rate * (1 - exp(-rate t)) along psi = 0.
  EXPECT_NEAR(chi[kX], 1.5 / rate * (1.0 - std::exp(-rate * t)), 1e-9);
  EXPECT_DOUBLE_EQ(chi[kY], 0.0);
}

TEST(Rk4, ConvergesAtFourthOrder) {
  const VesselParams p;
  State chi0;
  chi0 << 0, 0, 0.2, 0.3, 1.0, 0.2, 0.5, 0.1;
  const Input tau(20.0, 1.0, 2.0);
  const auto integrate = [&](double dt) {
    State chi = chi0;
    const int n = static_cast<int>(std::lround(1.0 / dt));
    for (int k = 0; k < n; ++k) chi = rk4_step(p, chi, tau, DisturbanceSource{}, k * dt, dt);
    return chi;
  };
  const State ref = integrate(0.0005);
  const double e1 = (integrate(0.02) - ref).norm();
  const double e2 = (integrate(0.01) - ref).norm();
  EXPECT_GT(e1 / e2, 12.0);  // 16 for an exact fourth-order method
  EXPECT_LT(e1 / e2, 20.0);
}

TEST(Rk4, EvaluatesTheDisturbanceAtStageTimes) {
  // With d_u = t and nothing else, u(T) = T^2 / (2 m11) exactly (RK4 integrates polynomials of degree 1 exactly).
  VesselParams p;
  p.x_u_kgps = 0.0;
  p.x_uu_kgpm = 0.0;
  DisturbanceSource ramp;
  ramp.evaluate = [](const void*, double t) { return Disturbance(t, 0.0, 0.0, 0.0); };
  State chi = State::Zero();
  for (int k = 0; k < 10; ++k) chi = rk4_step(p, chi, Input::Zero(), ramp, 0.1 * k, 0.1);
  EXPECT_NEAR(chi[kU], 1.0 / (2.0 * p.m11()), 1e-12);
}

}  // namespace
}  // namespace usv
