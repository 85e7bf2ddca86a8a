// What the solver says about Hessians double precision cannot factor and about problems whose
// scaling puts the attainable accuracy of x near primal_tol (docs/qp.md, "Status and outputs"):
// positive definite beyond ~1e14 is ill_conditioned, never not_convex; a negative eigenvalue well
// below the rounding level is not_convex; and `optimal` means every constraint holds within
// primal_tol at the returned x, checked here directly, on problems shaped like the MPC QP that
// came back optimal with a bound violated by 1.4e-6 (|g| = 5.5e11, cond(H) = 2e7).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <memory>
#include <random>

#include "qp_test_support.hpp"

namespace usv::qp::test {
namespace {

/// Q diag(eig) Q' for a random orthonormal Q (from a QR of a random matrix, via random_spd).
template <int N>
Eigen::Matrix<double, N, N> with_eigenvalues(std::mt19937_64& rng, const Eigen::Matrix<double, N, 1>& eig) {
  const Eigen::Matrix<double, N, N> spd = random_spd<N>(rng, 10.0);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> es(spd);
  const Eigen::Matrix<double, N, N> q = es.eigenvectors();
  const Eigen::Matrix<double, N, N> h = q * eig.asDiagonal() * q.transpose();
  return 0.5 * (h + h.transpose());
}

/// Eigenvalues from `smallest` to `largest`, log-spaced.
template <int N>
Eigen::Matrix<double, N, 1> spread(double smallest, double largest) {
  Eigen::Matrix<double, N, 1> eig;
  for (int i = 0; i < N; ++i) eig(i) = smallest * std::pow(largest / smallest, static_cast<double>(i) / (N - 1));
  return eig;
}

template <int N>
void expect_status_on_every_path(const QpProblem<N, N>& qp, QpStatus expected, const char* what) {
  auto s = std::make_unique<QpSolver<N, N>>();
  QpWorkingSet<N, N> empty;
  empty.clear();
  QpWorkingSet<N, N> full = empty;  // a warm start above kLazyGramLimit: the sweep at every N
  for (int i = 0; i < N; ++i) full.side[static_cast<std::size_t>(i)] = QpActive::kUpper;
  EXPECT_EQ(s->solve(qp), expected) << what << " N " << N << " cold";
  EXPECT_EQ(s->solve(qp, empty), expected) << what << " N " << N << " empty warm start";
  EXPECT_EQ(s->solve(qp, full), expected) << what << " N " << N << " full warm start";
}

template <int N>
void check_hessian_classes(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  QpProblem<N, N> qp;
  random_qp<N, N>(rng, RandomOptions{}, qp);
  qp.lb.setConstant(-1.0);
  qp.ub.setConstant(1.0);
  // Positive definite, condition 1.7e17 and 3e14 (the MPC's), smallest eigenvalue 2: one huge
  // direction beside a block with eigenvalues 2..5, whose pivots are then below the floor for sure
  // (rotated as a whole, rounding makes pivots of that size noise that may pass or fail).
  for (const double largest : {3.5e17, 6.3e14}) {
    Eigen::Matrix<double, N - 1, 1> small = spread<N - 1>(2.0, 5.0);
    qp.H.setZero();
    qp.H.template bottomRightCorner<N - 1, N - 1>() = with_eigenvalues<N - 1>(rng, small);
    qp.H(0, 0) = largest;
    expect_status_on_every_path<N>(qp, QpStatus::kIllConditioned, "positive definite beyond double precision");
  }
  // Semidefinite within rounding: one eigenvalue -1e-17 of the largest.
  Eigen::Matrix<double, N, 1> eig = spread<N>(1.0, 1e3);
  eig(0) = -1e-14;
  qp.H = with_eigenvalues<N>(rng, eig);
  expect_status_on_every_path<N>(qp, QpStatus::kIllConditioned, "semidefinite within rounding");
  // Indefinite beyond rounding: one eigenvalue -1e-9 of the largest, and one -1.
  for (const double negative : {-1e-6, -1.0}) {
    eig(0) = negative;
    qp.H = with_eigenvalues<N>(rng, eig);
    expect_status_on_every_path<N>(qp, QpStatus::kNotConvex, "indefinite");
  }
  // A well-conditioned H still solves.
  qp.H = with_eigenvalues<N>(rng, spread<N>(2.0, 4e7));
  expect_status_on_every_path<N>(qp, QpStatus::kOptimal, "condition 2e7");
}

TEST(QpConditioning, BeyondDoublePrecisionIsIllConditionedAndIndefiniteIsNotConvex) {
  check_hessian_classes<21>(701);  // the sweep below N = 40
  check_hessian_classes<60>(702);  // the Cholesky factor from N = 40
}

/// Largest violation of a bound or row at x, by Eigen's A x.
template <int N, int M>
double violation(const QpProblem<N, M>& qp, const Eigen::Matrix<double, N, 1>& x) {
  const Eigen::Matrix<double, M, 1> ax = qp.A * x;
  double worst = 0.0;
  for (int i = 0; i < N; ++i) worst = std::max({worst, x(i) - qp.ub(i), qp.lb(i) - x(i)});
  for (int r = 0; r < M; ++r) worst = std::max({worst, ax(r) - qp.ubA(r), qp.lbA(r) - ax(r)});
  return worst;
}

template <int N>
void check_badly_scaled(std::uint64_t seed, int count) {
  // Like follower2's QP 123 of the case-1 article dump: H of condition 2e7 (eigenvalues 2..4e7),
  // |g| ~ 5e11, increments within +-10 and cumulative rows within +-4: most bounds active, and
  // x = -H^-1 (g + A' lambda) is a difference of terms ~1e11 apart.
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  RandomOptions opt;
  opt.rows = RowKind::kCumulative;
  opt.box_on_all = true;
  opt.equality_share = 0.0;
  auto qp = std::make_unique<QpProblem<N, N>>();
  auto s = std::make_unique<QpSolver<N, N>>();
  int optimal = 0;
  for (int k = 0; k < count; ++k) {
    random_qp<N, N>(rng, opt, *qp);
    qp->H = with_eigenvalues<N>(rng, spread<N>(2.0, 4e7));
    for (int i = 0; i < N; ++i) qp->g(i) = 5e11 * normal(rng);
    qp->lb.setConstant(-10.0);
    qp->ub.setConstant(10.0);
    qp->lbA.setConstant(-4.0);
    qp->ubA.setConstant(4.0);
    for (const bool warm : {false, true}) {
      const QpStatus st = warm ? s->solve(*qp, s->working_set()) : s->solve(*qp);
      if (st != QpStatus::kOptimal) {
        EXPECT_EQ(st, QpStatus::kIllConditioned) << k;
        continue;
      }
      ++optimal;
      // primal_tol, plus the rounding of Eigen's A x (sums of up to N terms of size 10).
      EXPECT_LE((violation<N, N>(*qp, s->x())), 1e-9 + 1e-13) << "k " << k << (warm ? " warm" : " cold");
    }
  }
  EXPECT_GT(optimal, 2 * count * 9 / 10);
}

TEST(QpConditioning, OptimalMeansEveryConstraintHoldsWithinPrimalTolAtTheReturnedX) {
  check_badly_scaled<21>(711, 100);
  check_badly_scaled<60>(712, 40);
}

}  // namespace
}  // namespace usv::qp::test
