// The process model's propagation: the covariance step against the exact discretization of the
// linearized model (Van Loan's matrix exponential, unsupported/MatrixFunctions), running and held,
// the mean against rk4_step, the Jacobian against central differences, the noise intensities
// against their definitions, the sparse products against dense ones.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "estimation/process_model.hpp"
#include "model/vessel_model.hpp"
#include "test_linalg.hpp"

namespace usv::est {
namespace {

EkfVector random_process_state(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  EkfVector s;
  s << 30 * uni(rng), 30 * uni(rng), 0.3 * uni(rng), 3.0 * uni(rng), 0.2 + std::abs(uni(rng)), 0.3 * uni(rng),
      0.5 * uni(rng), 0.4 * uni(rng), 0.01 * uni(rng), 0.01 * uni(rng), 0.0, 0.0, 0.0, 0.0;
  return s;
}

TEST(ProcessModel, CovarianceStepMatchesTheExactDiscretization) {
  // Van Loan: exp([[-A, Qc], [0, A']] h) = [[., Phi^-1 Qd], [0, Phi']], Phi = exp(A h). The step
  // takes Phi to third order, (omega h)^4 / 24 = 5e-7 relative at h = 10 ms for the fastest mode
  // (roll, omega = 5.8 rad/s), and Qd by the trapezoidal rule, (omega h)^2 / 12 = 3e-4 relative.
  const VesselParams params;
  ProcessNoise noise;
  noise.position_psd_m2ps = 1e-4;
  const ProcessModel model = make_process_model(params, noise);
  std::mt19937_64 rng(6);
  for (int trial = 0; trial < 50; ++trial) {
    const bool held = trial % 2 == 1;
    const EkfVector& qc = held ? model.qc_held : model.qc_running;
    EkfVector s = random_process_state(rng);
    const EkfVector s0 = s;
    Eigen::MatrixXd p0(kEkfStateDim, kEkfStateDim);
    usv::test::random_spd_into(rng, 1e3, p0);
    p0 *= 1e-3;
    const double h = 0.01;
    const Eigen::MatrixXd a = ekf_jacobian(model, s, held);
    const int n = kEkfStateDim;
    Eigen::MatrixXd van_loan = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    van_loan.topLeftCorner(n, n) = -a * h;
    van_loan.topRightCorner(n, n) = Eigen::MatrixXd(qc.asDiagonal()) * h;
    van_loan.bottomRightCorner(n, n) = a.transpose() * h;
    const Eigen::MatrixXd e = van_loan.exp();
    const Eigen::MatrixXd phi = e.bottomRightCorner(n, n).transpose();
    const Eigen::MatrixXd qd = phi * e.topRightCorner(n, n);
    const Eigen::MatrixXd exact = phi * p0 * phi.transpose() + qd;
    EkfMatrix p = p0;
    propagate(model, held, Input(10.0, 0.1, -0.3), Disturbance(1.0, -0.5, 0.05, 0.2), h, s, p);
    // Held, the roll moment noise makes Qd a large part of the result: there the second bound.
    if (!held) {
      EXPECT_LT((Eigen::MatrixXd(p) - exact).norm(), 1e-5 * exact.norm()) << trial;
    }
    EXPECT_LT((Eigen::MatrixXd(p) - exact).norm(), 1e-6 * exact.norm() + 1e-3 * qd.norm()) << trial;
    EXPECT_EQ((p - p.transpose()).cwiseAbs().maxCoeff(), 0.0);
    // The noise part alone, from P = 0.
    EkfMatrix q_only = EkfMatrix::Zero();
    EkfVector s_again = s0;
    propagate(model, held, Input::Zero(), Disturbance::Zero(), h, s_again, q_only);
    EXPECT_LT((Eigen::MatrixXd(q_only) - qd).norm(), 1e-3 * qd.norm()) << trial;
  }
}

TEST(ProcessModel, MeanIsTheVesselModelUnderRk4AndTheOtherStatesAreHeld) {
  const VesselParams params;
  const ProcessModel model = make_process_model(params, ProcessNoise{});
  std::mt19937_64 rng(7);
  const Disturbance d_hat(2.0, -1.0, 0.1, 0.5);
  const Input tau(15.0, 0.2, -0.4);
  struct Held {
    Disturbance d;
  } held{d_hat};
  DisturbanceSource source;
  source.context = &held;
  source.evaluate = [](const void* c, double) { return static_cast<const Held*>(c)->d; };
  for (int trial = 0; trial < 20; ++trial) {
    EkfVector s = random_process_state(rng);
    const EkfVector before = s;
    EkfMatrix p = EkfMatrix::Identity();
    propagate(model, false, tau, d_hat, 0.01, s, p);
    EXPECT_EQ(s.head<kStateDim>(), rk4_step(params, before.head<kStateDim>(), tau, source, 3.0, 0.01));
    EXPECT_EQ(s.tail<4>(), before.tail<4>());
    EXPECT_EQ(propagate_mean(params, before.head<kStateDim>(), tau, d_hat, 0.01), State(s.head<kStateDim>()));
    const EkfVector f = ekf_dynamics(model, before, tau, d_hat, false);
    EXPECT_EQ(f.head<kStateDim>(), vessel_dynamics(params, before.head<kStateDim>(), tau, d_hat));
    EXPECT_EQ(f.tail<4>(), Eigen::Vector4d::Zero());
  }
}

TEST(ProcessModel, JacobianMatchesCentralDifferences) {
  const VesselParams params;
  const ProcessModel model = make_process_model(params, ProcessNoise{});
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const bool held = trial % 2 == 0;
    EkfVector s = random_process_state(rng);
    s[kForceErrorU] = 2.0 * uni(rng);
    s[kForceErrorV] = 2.0 * uni(rng);
    const Input tau(12.0, 0.3, -0.2);
    const Disturbance d_hat(1.0, 0.5, -0.1, 0.2);
    EkfMatrix numeric;
    for (int j = 0; j < kEkfStateDim; ++j) {
      const double step = 1e-6 * std::max(1.0, std::abs(s[j]));
      EkfVector plus = s, minus = s;
      plus[j] += step;
      minus[j] -= step;
      numeric.col(j) = (ekf_dynamics(model, plus, tau, d_hat, held) - ekf_dynamics(model, minus, tau, d_hat, held)) /
                       (2.0 * step);
    }
    EXPECT_LT((ekf_jacobian(model, s, held) - numeric).norm(), 1e-6 * std::max(1.0, numeric.norm())) << trial;
  }
}

TEST(ProcessModel, NoiseIntensitiesFollowFromTheirDefinitions) {
  const VesselParams params;
  ProcessNoise noise;
  noise.surge_force_psd_n2s = 2.0;
  noise.sway_force_psd_n2s = 3.0;
  noise.roll_moment_psd_n2m2s = 0.01;
  noise.yaw_moment_psd_n2m2s = 0.5;
  noise.roll_gyro_bias_psd_rad2ps3 = 1e-9;
  noise.yaw_gyro_bias_psd_rad2ps3 = 2e-9;
  noise.position_psd_m2ps = 1e-6;
  noise.surge_error_sigma_n = 2.0;
  noise.sway_error_sigma_n = 1.0;
  noise.force_error_time_s = 4.0;
  noise.surge_held_drift_psd_n2ps = 7.0;
  noise.sway_held_drift_psd_n2ps = 0.5;
  noise.roll_moment_held_psd_n2m2s = 0.02;
  noise.yaw_moment_held_psd_n2m2s = 1.5;
  const ProcessModel model = make_process_model(params, noise);
  const EkfVector& qc = model.qc_running;
  const double m11 = 30.48 + 0.93, m22 = 30.48 + 35.3, m33 = 0.177 + 0.00141, m44 = 3.45 + 4.88;
  EXPECT_DOUBLE_EQ(qc[kU], 2.0 / (m11 * m11));
  EXPECT_DOUBLE_EQ(qc[kV], 3.0 / (m22 * m22));
  EXPECT_DOUBLE_EQ(qc[kP], 0.01 / (m33 * m33));
  EXPECT_DOUBLE_EQ(qc[kR], 0.5 / (m44 * m44));
  EXPECT_EQ(qc[kBiasP], 1e-9);
  EXPECT_EQ(qc[kBiasR], 2e-9);
  EXPECT_EQ(qc[kX], 1e-6);
  EXPECT_EQ(qc[kY], 1e-6);
  EXPECT_EQ(qc[kPhi], 0.0);
  EXPECT_EQ(qc[kPsi], 0.0);
  // Gauss-Markov e' = -e / T + w has the stationary variance PSD(w) T / 2 = sigma^2.
  EXPECT_DOUBLE_EQ(qc[kForceErrorU] * 4.0 / 2.0, 4.0);
  EXPECT_DOUBLE_EQ(qc[kForceErrorV] * 4.0 / 2.0, 1.0);
  EXPECT_DOUBLE_EQ(model.force_error_decay_ps, 0.25);
  EXPECT_EQ(model.qc_held[kForceErrorU], 7.0);
  EXPECT_EQ(model.qc_held[kForceErrorV], 0.5);
  EXPECT_DOUBLE_EQ(model.qc_held[kP], 0.02 / (m33 * m33));
  EXPECT_DOUBLE_EQ(model.qc_held[kR], 1.5 / (m44 * m44));
  for (const int i : {int{kX}, int{kY}, int{kPhi}, int{kPsi}, int{kU}, int{kV}, int{kBiasP}, int{kBiasR}}) EXPECT_EQ(model.qc_held[i], qc[i]) << i;
}

TEST(ProcessModel, StationaryForceErrorVarianceIsSigmaSquared) {
  // Propagating only the consider states for 60 s (40 correlation times) from zero variance
  // reaches sigma^2; held, the variance grows by the drift PSD per second.
  const ProcessModel model = make_process_model(VesselParams{}, ProcessNoise{});
  EkfVector s = EkfVector::Zero();
  s[kU] = 1.0;
  EkfMatrix p = 1e-6 * EkfMatrix::Identity();
  p(kForceErrorU, kForceErrorU) = 0.0;
  p(kForceErrorV, kForceErrorV) = 0.0;
  for (int k = 0; k < 6000; ++k) propagate(model, false, Input(13.5, 0, 0), Disturbance::Zero(), 0.01, s, p);
  EXPECT_NEAR(p(kForceErrorU, kForceErrorU), 3.0 * 3.0, 1e-3 * 3.0 * 3.0);
  EXPECT_NEAR(p(kForceErrorV, kForceErrorV), 2.5 * 2.5, 1e-3 * 2.5 * 2.5);
  const double before = p(kForceErrorU, kForceErrorU);
  for (int k = 0; k < 100; ++k) propagate(model, true, Input(13.5, 0, 0), Disturbance::Zero(), 0.01, s, p);
  EXPECT_NEAR(p(kForceErrorU, kForceErrorU) - before, 10.0, 1e-9);
}

TEST(SparseEntries, ProductsEqualDenseProducts) {
  std::mt19937_64 rng(10);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    EkfMatrix a = EkfMatrix::Zero();
    for (int k = 0; k < 30; ++k) a(static_cast<int>(12 * (0.5 + 0.5 * uni(rng))) % 12, (3 * k + trial) % 12) = uni(rng);
    SparseEntries<kEkfStateDim> sparse;
    sparse.assign(a);
    EXPECT_EQ(sparse.size(), static_cast<int>((a.array() != 0.0).count()));
    SparseEntries<kEkfStateDim>::RowMajorMatrix m, out;
    for (int i = 0; i < kEkfStateDim; ++i)
      for (int j = 0; j < kEkfStateDim; ++j) m(i, j) = uni(rng);
    out = m;
    sparse.multiply_add(0.7, m, out);
    EXPECT_LT((Eigen::MatrixXd(out) - (Eigen::MatrixXd(m) + 0.7 * Eigen::MatrixXd(a) * Eigen::MatrixXd(m))).norm(),
              1e-13);
    EkfVector v, w;
    for (int i = 0; i < kEkfStateDim; ++i) v[i] = uni(rng);
    w = v;
    sparse.multiply_add(-1.5, v, w);
    EXPECT_LT((w - (v - 1.5 * a * v)).norm(), 1e-13);
    EXPECT_LT((Eigen::MatrixXd(sparse.times_diagonal(v)) - Eigen::MatrixXd(a * v.asDiagonal())).norm(), 1e-15);
  }
}

TEST(ProcessModel, CorrectionIsCarriedByTheMatrixExponential) {
  const VesselParams params;
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const State chi = random_process_state(rng).head<kStateDim>();
    const StateJacobian a = vessel_state_jacobian(params, chi);
    SparseEntries<kStateDim> sparse;
    sparse.assign(a);
    State delta;
    delta << 0.01, -0.02, 0.003, 0.004, 0.01, -0.005, 0.02, 0.001;
    const State exact = (Eigen::MatrixXd(a) * 0.01).exp() * delta;
    State carried = delta;
    propagate_correction(sparse, 0.01, carried);
    EXPECT_LT((carried - exact).norm(), 1e-6 * exact.norm()) << trial;
  }
}

}  // namespace
}  // namespace usv::est
