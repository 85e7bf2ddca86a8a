// The two representations of H^-1 (control/qp/hessian_factor.hpp) against independent truths on
// seeded random SPD matrices: the Cholesky factor reconstructs H (L L' - H) and its solves leave
// small residuals (H x - b); the sweep's -H^-1 times H is -I; both refuse what is not positive
// definite. Sizes cover odd and even N (the sweep pads odd N) and the MPC's 21 and 60.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include "qp/hessian_factor.hpp"
#include "test_linalg.hpp"

namespace usv::qp {
namespace {

constexpr double kFactorEps = std::numeric_limits<double>::epsilon();

template <int N>
Eigen::Matrix<double, N, N> random_spd(std::mt19937_64& rng, double condition) {
  Eigen::Matrix<double, N, N> h;
  usv::test::random_spd_into(rng, condition, h);
  return h;
}

template <int N>
void check_cholesky(std::uint64_t seed, double condition) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto factor = std::make_unique<CholeskyFactor<N>>();
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Matrix<double, N, N> h = random_spd<N>(rng, condition);
    ASSERT_TRUE(factor->factor(h, 1e-14)) << "N " << N << " trial " << trial;
    Eigen::Matrix<double, N, N> l = Eigen::Matrix<double, N, N>::Zero();
    for (int i = 0; i < N; ++i) {
      for (int j = 0; j <= i; ++j) l(i, j) = factor->l(i, j);
    }
    const double h_norm = h.template lpNorm<Eigen::Infinity>();
    // Backward stability of Cholesky: |L L' - H| is a few N eps |H|, whatever the condition.
    EXPECT_LE((l * l.transpose() - h).template lpNorm<Eigen::Infinity>(), 4.0 * N * kFactorEps * h_norm)
        << "N " << N << " trial " << trial;
    // Solves: residual |H x - b| small against |H| |x|.
    Eigen::Matrix<double, N, 1> b;
    for (int i = 0; i < N; ++i) b(i) = normal(rng);
    Eigen::Matrix<double, N, 1> x = b;
    factor->solve(x.data());
    EXPECT_LE((h * x - b).template lpNorm<Eigen::Infinity>(),
              8.0 * N * kFactorEps * h_norm * x.template lpNorm<Eigen::Infinity>())
        << "N " << N << " trial " << trial;
    // negative_solve is -solve on the padded vector, bit for bit.
    typename CholeskyFactor<N>::VectorP rhs = CholeskyFactor<N>::VectorP::Zero();
    rhs.template head<N>() = b;
    typename CholeskyFactor<N>::VectorP out;
    factor->negative_solve(rhs, out);
    for (int i = 0; i < N; ++i) EXPECT_EQ(out(i), -x(i));
    // solve_unit(i) is the solve of e_i (same operations but for the skipped zeros).
    for (int i = 0; i < N; ++i) {
      Eigen::Matrix<double, N, 1> unit = Eigen::Matrix<double, N, 1>::Unit(i);
      factor->solve(unit.data());
      Eigen::Matrix<double, N, 1> fast;
      factor->solve_unit(i, fast.data());
      EXPECT_LE((fast - unit).template lpNorm<Eigen::Infinity>(), 1e-13 * unit.template lpNorm<Eigen::Infinity>())
          << "N " << N << " unit " << i;
    }
  }
}

template <int N>
void check_sweep(std::uint64_t seed, double condition) {
  std::mt19937_64 rng(seed);
  auto sweep = std::make_unique<SweptInverse<N>>();
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Matrix<double, N, N> h = random_spd<N>(rng, condition);
    ASSERT_TRUE(sweep->factor(h, 1e-14)) << "N " << N << " trial " << trial;
    Eigen::Matrix<double, N, N> neg_inv;
    for (int j = 0; j < N; ++j) {
      const double* col = sweep->negative_inverse_column(j);
      for (int i = 0; i < N; ++i) neg_inv(i, j) = col[i];
    }
    // (-H^-1) H = -I to within cond(H) rounding (Gauss-Jordan without pivoting: a larger constant
    // than a triangular solve, 1.6e-7 at N = 5, cond 1e6); symmetric.
    const Eigen::Matrix<double, N, N> identity = Eigen::Matrix<double, N, N>::Identity();
    EXPECT_LE((neg_inv * h + identity).template lpNorm<Eigen::Infinity>(), 1e3 * N * kFactorEps * condition)
        << "N " << N << " trial " << trial;
    EXPECT_LE((neg_inv - neg_inv.transpose()).template lpNorm<Eigen::Infinity>(),
              1e-13 * neg_inv.template lpNorm<Eigen::Infinity>());
    // negative_solve multiplies by -H^-1, and keeps the padding at zero.
    typename SweptInverse<N>::VectorP rhs = SweptInverse<N>::VectorP::Zero();
    for (int i = 0; i < N; ++i) rhs(i) = static_cast<double>(i % 5) - 2.0;
    typename SweptInverse<N>::VectorP out;
    sweep->negative_solve(rhs, out);
    const Eigen::Matrix<double, N, 1> expect = -h.ldlt().solve(rhs.template head<N>());
    EXPECT_LE((out.template head<N>() - expect).template lpNorm<Eigen::Infinity>(),
              1e3 * N * kFactorEps * condition * (1.0 + expect.template lpNorm<Eigen::Infinity>()));
    for (int i = N; i < SweptInverse<N>::kPad; ++i) EXPECT_EQ(out(i), 0.0);
  }
}

TEST(HessianFactor, CholeskyReconstructsHAndSolvesWithSmallResiduals) {
  check_cholesky<1>(401, 1.0);
  check_cholesky<2>(402, 1e3);
  check_cholesky<5>(403, 1e6);
  check_cholesky<8>(404, 1e8);
  check_cholesky<21>(405, 1e4);
  check_cholesky<60>(406, 1e8);
}

TEST(HessianFactor, SweptInverseTimesHIsMinusIdentity) {
  check_sweep<1>(411, 1.0);
  check_sweep<2>(412, 1e3);
  check_sweep<5>(413, 1e6);
  check_sweep<8>(414, 1e8);
  check_sweep<21>(415, 1e4);
  check_sweep<60>(416, 1e8);
}

TEST(HessianFactor, BothRefuseWhatIsNotPositiveDefinite) {
  const Eigen::Matrix4d good = Eigen::Vector4d(4, 3, 2, 1).asDiagonal();
  Eigen::Matrix4d indefinite = good;
  indefinite(1, 1) = -3.0;
  Eigen::Matrix4d singular = good;
  singular(2, 2) = 0.0;
  Eigen::Matrix4d coupled = Eigen::Matrix4d::Identity();  // eigenvalues 1 +- 1.5: one negative
  coupled(0, 3) = coupled(3, 0) = 1.5;
  CholeskyFactor<4> chol;
  SweptInverse<4> sweep;
  for (const Eigen::Matrix4d& h : {Eigen::Matrix4d(Eigen::Matrix4d::Zero()), Eigen::Matrix4d(-good), indefinite,
                                   singular, coupled}) {
    EXPECT_FALSE(chol.factor(h, 1e-14)) << h;
    EXPECT_FALSE(sweep.factor(h, 1e-14)) << h;
  }
  EXPECT_TRUE(chol.factor(good, 1e-14));
  EXPECT_TRUE(sweep.factor(good, 1e-14));
}

}  // namespace
}  // namespace usv::qp
