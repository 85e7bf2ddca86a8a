#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "mpc/riccati.hpp"
#include "test_linalg.hpp"

namespace usv::mpc {
namespace {

using usv::test::spectral_radius;
using usv::test::dare_residual;
using usv::test::lyapunov_residual;

TEST(Dare, ScalarCaseMatchesClosedForm) {
  // x = a^2 x - a^2 b^2 x^2 / (r + b^2 x) + q  <=>  b^2 x^2 + (r - a^2 r - q b^2) x - q r = 0.
  const double a = 1.2, b = 0.5, q = 2.0, r = 0.7;
  Eigen::Matrix<double, 1, 1> x, k;
  ASSERT_EQ((solve_dare<1, 1>(Eigen::Matrix<double, 1, 1>(a), Eigen::Matrix<double, 1, 1>(b),
                             Eigen::Matrix<double, 1, 1>(q), Eigen::Matrix<double, 1, 1>(r), x, k)),
            MatrixEquationStatus::kConverged);
  const double qa = b * b, qb = r - a * a * r - q * b * b, qc = -q * r;
  const double root = (-qb + std::sqrt(qb * qb - 4 * qa * qc)) / (2 * qa);
  EXPECT_NEAR(x(0, 0), root, 1e-12 * root);
  EXPECT_NEAR(k(0, 0), -b * root * a / (r + b * b * root), 1e-12);
}

TEST(Dare, RandomSystemsHaveSmallResidualAndStableClosedLoop) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    Eigen::Matrix<double, 11, 11> a;
    Eigen::Matrix<double, 11, 3> b;
    for (int i = 0; i < 11; ++i) {
      for (int j = 0; j < 11; ++j) a(i, j) = 0.3 * n(rng);
      for (int j = 0; j < 3; ++j) b(i, j) = n(rng);
    }
    a += Eigen::Matrix<double, 11, 11>::Identity();  // some unstable modes
    const Eigen::Matrix<double, 11, 11> q = Eigen::Matrix<double, 11, 11>::Identity() * 10.0;
    const Eigen::Matrix<double, 3, 3> r = Eigen::Matrix<double, 3, 3>::Identity();
    Eigen::Matrix<double, 11, 11> x;
    Eigen::Matrix<double, 3, 11> k;
    ASSERT_EQ((solve_dare<11, 3>(a, b, q, r, x, k)), MatrixEquationStatus::kConverged) << trial;
    EXPECT_LT(dare_residual(a, b, q, r, x) / x.norm(), 1e-9) << trial;
    EXPECT_LT(spectral_radius(a + b * k), 1.0) << trial;
  }
}

TEST(Lyapunov, ResidualIsSmallAndMatchesTheDareWhenMuIsOne) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::Matrix<double, 6, 6> a;
    Eigen::Matrix<double, 6, 2> b;
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j < 6; ++j) a(i, j) = 0.4 * n(rng);
      for (int j = 0; j < 2; ++j) b(i, j) = n(rng);
    }
    a += Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::Matrix<double, 6, 6> q = Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::Matrix<double, 2, 2> r = 0.5 * Eigen::Matrix<double, 2, 2>::Identity();
    Eigen::Matrix<double, 6, 6> x;
    Eigen::Matrix<double, 2, 6> k;
    ASSERT_EQ((solve_dare<6, 2>(a, b, q, r, x, k)), MatrixEquationStatus::kConverged);
    const Eigen::Matrix<double, 6, 6> ak = a + b * k;
    const Eigen::Matrix<double, 6, 6> qk = q + k.transpose() * r * k;
    Eigen::Matrix<double, 6, 6> p;
    ASSERT_EQ(solve_discrete_lyapunov<6>(ak, qk, p), MatrixEquationStatus::kConverged);
    // Backward error: the residual against the size of the terms that cancel in it (|A_K|^2 |P|
    // can be far above |P| for a lightly damped closed loop; FMA on aarch64 moves the last bits).
    const double scale = ak.norm() * ak.norm() * p.norm() + p.norm() + qk.norm();
    EXPECT_LT(lyapunov_residual(ak, qk, p) / scale, 1e-12);
    EXPECT_LT((p - x).norm() / x.norm(), 1e-9);  // mu = 1: the Lyapunov weight is the Riccati solution
  }
}

TEST(Lyapunov, ReportsAnUnstableMatrix) {
  Eigen::Matrix<double, 2, 2> a;
  a << 1.01, 0.0, 0.0, 0.5;
  Eigen::Matrix<double, 2, 2> p;
  EXPECT_NE(solve_discrete_lyapunov<2>(a, Eigen::Matrix<double, 2, 2>::Identity(), p),
            MatrixEquationStatus::kConverged);
}

TEST(TerminalLevel, EllipsoidTouchesTheClosestFace) {
  // P = diag(1, 4): the ellipsoid x1^2 + 4 x2^2 <= a; faces x1 <= 2 and x2 <= 0.5.
  Eigen::Matrix2d p_inv = Eigen::Vector2d(1.0, 0.25).asDiagonal();
  Eigen::Matrix<double, 2, 2> rows = Eigen::Matrix2d::Identity();
  const double a = ellipsoid_level_inside_polytope<2, 2>(p_inv, rows, Eigen::Vector2d(2.0, 0.5));
  EXPECT_NEAR(a, 1.0, 1e-12);  // min(4 / 1, 0.25 / 0.25)
  // Sampled boundary points stay inside both faces.
  for (int i = 0; i < 360; ++i) {
    const double t = i * 3.14159265358979 / 180.0;
    const Eigen::Vector2d xi(std::sqrt(a) * std::cos(t), std::sqrt(a) * 0.5 * std::sin(t));
    EXPECT_LE(xi.x(), 2.0 + 1e-12);
    EXPECT_LE(xi.y(), 0.5 + 1e-12);
  }
}

using Mat1 = Eigen::Matrix<double, 1, 1>;

TEST(Dare, AnUnstabilizableSystemIsNotReportedConverged) {
  // a = 2 with no input (b = 0): the cost of every initial state is infinite. The doubling's
  // H_k = q (1 + 4)(1 + 4^2)(1 + 4^4)... grows past 1e154, where H_k.norm() overflows; the
  // relative-change test must not read that as convergence (it did: kConverged, X = 6e307).
  Mat1 x, k;
  EXPECT_EQ((solve_dare<1, 1>(Mat1(2.0), Mat1(0.0), Mat1(1.0), Mat1(1.0), x, k)), MatrixEquationStatus::kNotFinite);
  // With b != 0 the same plant is stabilizable and the DARE converges.
  EXPECT_EQ((solve_dare<1, 1>(Mat1(2.0), Mat1(1.0), Mat1(1.0), Mat1(1.0), x, k)), MatrixEquationStatus::kConverged);
  // Closed form: x^2 - 4x - 1 = 0, k = -2x / (1 + x), closed loop a + b k = 0.38.
  EXPECT_NEAR(x(0, 0), 2.0 + std::sqrt(5.0), 1e-12 * x(0, 0));
  EXPECT_NEAR(k(0, 0), -2.0 * x(0, 0) / (1.0 + x(0, 0)), 1e-12);
  EXPECT_LT(std::fabs(2.0 + k(0, 0)), 1.0);
}

}  // namespace
}  // namespace usv::mpc
