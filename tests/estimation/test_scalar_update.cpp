// The scalar Joseph-form update: positive definite over long random sequences, equal to the batch
// Kalman update with a dense matrix inverse (computed here) for a linear case, equal to the short
// form with the optimal gain, and the gate.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

#include "estimation/scalar_update.hpp"
#include "test_linalg.hpp"

namespace usv::est {
namespace {

constexpr int kN = 10;
using Vec = Eigen::Matrix<double, kN, 1>;
using Mat = Eigen::Matrix<double, kN, kN>;
using Row = Eigen::Matrix<double, 1, kN>;

Mat random_spd(std::mt19937_64& rng, double condition) {
  Eigen::MatrixXd h(kN, kN);
  usv::test::random_spd_into(rng, condition, h);
  return h;
}

double min_eigenvalue(const Mat& p) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(Eigen::MatrixXd(p), Eigen::EigenvaluesOnly);
  return solver.eigenvalues().minCoeff();
}

TEST(JosephUpdate, KeepsCovarianceSymmetricPositiveDefiniteOverLongRandomSequences) {
  // 20 000 fusions (half of them with two consider states) of random sparse and dense rows with
  // variances from 1e-8 to 1e2 (down to a
  // thousandth of the prior variance of the measured combination: nearly exact measurements), a
  // random prediction every 10. Eigenvalues are checked every 100 steps, relative to the largest.
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::uniform_int_distribution<int> index(0, kN - 1);
  Vec x = Vec::Zero();
  Mat p = random_spd(rng, 1e4);
  int fused = 0;
  for (int step = 0; step < 20000; ++step) {
    Row h = Row::Zero();
    if (step % 3 == 0) {
      for (int j = 0; j < kN; ++j) h[j] = uni(rng);
    } else {
      h[index(rng)] = 1.0;
      h[index(rng)] += uni(rng);
    }
    const double variance = std::pow(10.0, -8.0 + 10.0 * (0.5 + 0.5 * uni(rng)));
    ScalarUpdateReport report;
    // Every other one with the last two states as consider states (Schmidt gain).
    const double gate = std::numeric_limits<double>::infinity();
    const ScalarUpdateStatus status = step % 2 == 0 ? fuse_scalar<kN>(x, p, h, uni(rng), variance, gate, report)
                                                    : fuse_scalar<kN, 2>(x, p, h, uni(rng), variance, gate, report);
    ASSERT_EQ(status, ScalarUpdateStatus::kFused) << step;
    ++fused;
    ASSERT_EQ((p - p.transpose()).cwiseAbs().maxCoeff(), 0.0) << step;
    if (step % 10 == 9) {
      Mat f = Mat::Identity();
      for (int j = 0; j < kN; ++j) f(index(rng), index(rng)) += 0.1 * uni(rng);
      const Mat q = 1e-4 * random_spd(rng, 10.0);
      p = f * p * f.transpose() + q;
      p = 0.5 * (p + p.transpose());
    }
    if (step % 100 == 99) {
      const double largest = p.diagonal().maxCoeff();
      ASSERT_GT(min_eigenvalue(p), 1e-14 * largest) << step;
    }
  }
  EXPECT_EQ(fused, 20000);
}

TEST(JosephUpdate, EqualsTheBatchKalmanUpdateOfALinearMeasurement) {
  // Independent measurements fused one scalar at a time equal the batch update
  //   K = P H' (H P H' + R)^-1,  x+ = x + K (z - H x),  P+ = (I - K H) P
  // with the dense inverse (the closed form), to rounding.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const int m = 1 + trial % 6;
    const Mat p0 = random_spd(rng, 1e3);
    Vec x0;
    for (int j = 0; j < kN; ++j) x0[j] = normal(rng);
    Eigen::MatrixXd h(m, kN);
    Eigen::VectorXd z(m), r(m);
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < kN; ++j) h(i, j) = normal(rng);
      z[i] = normal(rng);
      r[i] = 0.01 + std::abs(normal(rng));
    }
    const Eigen::MatrixXd s = h * p0 * h.transpose() + Eigen::MatrixXd(r.asDiagonal());
    const Eigen::MatrixXd k = p0 * h.transpose() * s.inverse();
    const Eigen::VectorXd x_batch = x0 + k * (z - h * x0);
    const Eigen::MatrixXd p_batch = (Eigen::MatrixXd::Identity(kN, kN) - k * h) * p0;
    Vec x = x0;
    Mat p = p0;
    for (int i = 0; i < m; ++i) {
      const Row hi = h.row(i);
      ScalarUpdateReport report;
      ASSERT_EQ(fuse_scalar<kN>(x, p, hi, z[i] - hi.dot(x), r[i], std::numeric_limits<double>::infinity(), report),
                ScalarUpdateStatus::kFused);
    }
    EXPECT_LT((x - x_batch).norm(), 1e-10 * (1.0 + x_batch.norm())) << trial;
    EXPECT_LT((p - p_batch).norm(), 1e-10 * p0.norm()) << trial;
  }
}

TEST(JosephUpdate, EqualsTheShortFormWithTheOptimalGain) {
  std::mt19937_64 rng(4);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Mat p0 = random_spd(rng, 100.0);
    Row h;
    for (int j = 0; j < kN; ++j) h[j] = normal(rng);
    const double r = 0.1 + std::abs(normal(rng));
    const Vec k = p0 * h.transpose() / (h.dot(p0 * h.transpose()) + r);
    const Mat short_form = (Mat::Identity() - k * h) * p0;
    Vec x = Vec::Zero();
    Mat p = p0;
    ScalarUpdateReport report;
    fuse_scalar<kN>(x, p, h, 1.0, r, std::numeric_limits<double>::infinity(), report);
    EXPECT_LT((p - short_form).norm(), 1e-12 * p0.norm()) << trial;
    EXPECT_LT((x - k).norm(), 1e-12 * k.norm()) << trial;
  }
}

TEST(JosephUpdate, ConsiderStatesAreNeverEstimatedAndTheirCovarianceIsTheJosephOneOfTheirGain) {
  // Schmidt-Kalman: with the last two gains zeroed the update equals the dense Joseph formula
  // (I - K h) P (I - K h)' + K R K' for that gain, the consider states' mean and covariance
  // block stay, and the result differs from the optimal update (the short form would be wrong).
  std::mt19937_64 rng(12);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Mat p0 = random_spd(rng, 100.0);
    Row h;
    for (int j = 0; j < kN; ++j) h[j] = normal(rng);
    const double r = 0.1 + std::abs(normal(rng));
    const double s = h.dot(p0 * h.transpose()) + r;
    Vec k = p0 * h.transpose() / s;
    k.tail<2>().setZero();
    const Eigen::MatrixXd i_kh = Eigen::MatrixXd::Identity(kN, kN) - Eigen::MatrixXd(k * h);
    const Eigen::MatrixXd joseph = i_kh * Eigen::MatrixXd(p0) * i_kh.transpose() + r * Eigen::MatrixXd(k * k.transpose());
    Vec x = Vec::Zero();
    Mat p = p0;
    ScalarUpdateReport report;
    ASSERT_EQ((fuse_scalar<kN, 2>(x, p, h, 0.5, r, std::numeric_limits<double>::infinity(), report)),
              ScalarUpdateStatus::kFused);
    EXPECT_LT((Eigen::MatrixXd(p) - joseph).norm(), 1e-12 * p0.norm()) << trial;
    EXPECT_EQ(x.tail<2>(), Eigen::Vector2d::Zero());
    EXPECT_LT((x - 0.5 * k).norm(), 1e-12);
    EXPECT_LT((p.bottomRightCorner<2, 2>() - p0.bottomRightCorner<2, 2>()).norm(), 1e-12 * p0.norm());
    const Mat short_form = (Mat::Identity() - k * h) * p0;
    EXPECT_GT((p - short_form).norm(), 1e-6 * p0.norm()) << trial;
    EXPECT_DOUBLE_EQ(report.innovation_variance, s);
  }
}

TEST(JosephUpdate, GateRejectsWithoutTouchingTheEstimate) {
  Vec x = Vec::Ones();
  Mat p = Mat::Identity();
  Row h = Row::Zero();
  h[0] = 1.0;
  // S = 1 + 1 = 2: an innovation of 5 has NIS 12.5.
  ScalarUpdateReport report;
  EXPECT_EQ(fuse_scalar<kN>(x, p, h, 5.0, 1.0, 12.0, report), ScalarUpdateStatus::kRejectedByGate);
  EXPECT_DOUBLE_EQ(report.nis, 12.5);
  EXPECT_DOUBLE_EQ(report.innovation_variance, 2.0);
  EXPECT_EQ(x, Vec::Ones());
  EXPECT_EQ(p, Mat::Identity());
  EXPECT_EQ(fuse_scalar<kN>(x, p, h, 5.0, 1.0, 12.5, report), ScalarUpdateStatus::kFused);
  EXPECT_DOUBLE_EQ(x[0], 1.0 + 2.5);
  EXPECT_DOUBLE_EQ(p(0, 0), 0.5);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Vec held_x = x;
  const Mat held_p = p;
  EXPECT_EQ(fuse_scalar<kN>(x, p, h, nan, 1.0, 12.5, report), ScalarUpdateStatus::kBadInnovation);
  EXPECT_EQ(fuse_scalar<kN>(x, p, h, 1.0, 0.0, 12.5, report), ScalarUpdateStatus::kBadInnovation);
  EXPECT_EQ(fuse_scalar<kN>(x, p, h, 1.0, nan, 12.5, report), ScalarUpdateStatus::kBadInnovation);
  EXPECT_EQ(x, held_x);
  EXPECT_EQ(p, held_p);
}

}  // namespace
}  // namespace usv::est
