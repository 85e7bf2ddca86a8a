// The process model's propagation: the covariance step against the exact discretization of the
// linearized model (Van Loan's matrix exponential, unsupported/MatrixFunctions), the mean against
// rk4_step, the noise intensity against its definition.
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
      0.5 * uni(rng), 0.4 * uni(rng), 0.01 * uni(rng), 0.01 * uni(rng);
  return s;
}

TEST(ProcessModel, CovarianceStepMatchesTheExactDiscretization) {
  // Van Loan: exp([[-A, Qc], [0, A']] h) = [[., Phi^-1 Qd], [0, Phi']], Phi = exp(A h). The step
  // takes Phi and Qd to third order in h; at h = 10 ms the neglected terms are about
  // (omega h)^4 / 24 = 5e-7 relative in Phi and (omega h)^3 / 24 = 8e-6 in Qd (whose leading term
  // is of order h) for the fastest mode, roll at omega = 5.8 rad/s.
  const VesselParams params;
  ProcessNoise noise;
  noise.position_psd_m2ps = 1e-4;
  const EkfVector qc = process_noise_intensity(params, noise);
  std::mt19937_64 rng(6);
  for (int trial = 0; trial < 50; ++trial) {
    EkfVector s = random_process_state(rng);
    const EkfVector s0 = s;
    Eigen::MatrixXd p0(kEkfStateDim, kEkfStateDim);
    usv::test::random_spd_into(rng, 1e3, p0);
    p0 *= 1e-3;
    const double h = 0.01;
    const Eigen::MatrixXd a = ekf_jacobian(params, s);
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
    propagate(params, qc, Input(10.0, 0.1, -0.3), Disturbance(1.0, -0.5, 0.05, 0.2), h, s, p);
    EXPECT_LT((Eigen::MatrixXd(p) - exact).norm(), 1e-5 * exact.norm()) << trial;
    EXPECT_EQ((p - p.transpose()).cwiseAbs().maxCoeff(), 0.0);
    // The noise part alone, from P = 0.
    EkfMatrix q_only = EkfMatrix::Zero();
    EkfVector s_again = s0;
    propagate(params, qc, Input::Zero(), Disturbance::Zero(), h, s_again, q_only);
    EXPECT_LT((Eigen::MatrixXd(q_only) - qd).norm(), 1e-5 * qd.norm()) << trial;
  }
}

TEST(ProcessModel, MeanIsTheVesselModelUnderRk4AndTheBiasesAreHeld) {
  const VesselParams params;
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
    propagate(params, process_noise_intensity(params, ProcessNoise{}), tau, d_hat, 0.01, s, p);
    EXPECT_EQ(s.head<kStateDim>(), rk4_step(params, before.head<kStateDim>(), tau, source, 3.0, 0.01));
    EXPECT_EQ(s.tail<2>(), before.tail<2>());
    EXPECT_EQ(propagate_mean(params, before.head<kStateDim>(), tau, d_hat, 0.01), State(s.head<kStateDim>()));
    const EkfVector f = ekf_dynamics(params, before, tau, d_hat);
    EXPECT_EQ(f.head<kStateDim>(), vessel_dynamics(params, before.head<kStateDim>(), tau, d_hat));
    EXPECT_EQ(f.tail<2>(), Eigen::Vector2d::Zero());
  }
}

TEST(ProcessModel, NoiseIntensityIsTheForcePsdOverTheInertiaSquared) {
  const VesselParams params;
  ProcessNoise noise;
  noise.surge_force_psd_n2s = 2.0;
  noise.sway_force_psd_n2s = 3.0;
  noise.roll_moment_psd_n2m2s = 0.01;
  noise.yaw_moment_psd_n2m2s = 0.5;
  noise.roll_gyro_bias_psd_rad2ps3 = 1e-9;
  noise.yaw_gyro_bias_psd_rad2ps3 = 2e-9;
  noise.position_psd_m2ps = 1e-6;
  const EkfVector qc = process_noise_intensity(params, noise);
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
}

}  // namespace
}  // namespace usv::est
