// Solver paths the MPC relies on but the other QP tests reach rarely: the iteration cap at every
// value (and clamped outside [0, 100000]), convexity refusals on the warm-start shortcut, the
// refinement of an ill-conditioned unconstrained solution, the two ways of forming Gram rows, and
// the status names.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <climits>
#include <cmath>
#include <utility>

#include "qp_test_support.hpp"

namespace usv::qp::test {
namespace {

TEST(QpPaths, EveryIterationCapStopsOnTheProjectionOntoItsWorkingSet) {
  // Whatever the cap, the result is optimal within the cap or the last iterate of exactly `cap`
  // working-set changes: x is the projection onto the final working set (every constraint of it
  // holds with equality) and satisfies stationarity with the reported multipliers, whether the cap
  // falls on an addition, a removal or a step along a dual ray. (The multipliers are those of the
  // equality-constrained problem on that set and may have the wrong sign: see docs/quality.md.)
  std::mt19937_64 rng(31);
  RandomOptions opt;
  opt.equality_share = 0.15;
  QpProblem<10, 20> qp;
  QpSolver<10, 20> s;
  QpSolver<10, 20> reference;
  int capped = 0;
  for (int k = 0; k < 60; ++k) {
    random_qp<10, 20>(rng, opt, qp);
    ASSERT_EQ(reference.solve(qp), QpStatus::kOptimal) << k;
    for (int cap = 1; cap <= reference.iterations(); ++cap) {
      QpSettings settings;
      settings.max_iterations = cap;
      const QpStatus st = s.solve(qp, settings);
      if (st == QpStatus::kOptimal) {
        EXPECT_LE(s.iterations(), cap);
        EXPECT_LE((s.x() - reference.x()).lpNorm<Eigen::Infinity>(), 1e-9) << k << " cap " << cap;
        continue;
      }
      ASSERT_EQ(st, QpStatus::kIterationLimit) << k << " cap " << cap;
      ++capped;
      EXPECT_EQ(s.iterations(), cap);
      EXPECT_TRUE(s.x().allFinite());
      EXPECT_LE(kkt(qp, s).stationarity, 1e-9) << k << " cap " << cap;
      EXPECT_LE(s.working_set().size(), 10);
      const Eigen::Matrix<double, 20, 1> ax = qp.A * s.x();
      for (int i = 0; i < 30; ++i) {
        const QpActive side = s.working_set().side[static_cast<std::size_t>(i)];
        if (side == QpActive::kInactive) continue;
        const double value = i < 10 ? s.x()(i) : ax(i - 10);
        const double lo = i < 10 ? qp.lb(i) : qp.lbA(i - 10);
        const double hi = i < 10 ? qp.ub(i) : qp.ubA(i - 10);
        const double bound = side == QpActive::kLower ? lo : hi;
        EXPECT_NEAR(value, bound, 1e-9 * (1.0 + std::fabs(bound))) << k << " cap " << cap << " constraint " << i;
      }
    }
  }
  EXPECT_GT(capped, 200);
}

TEST(QpPaths, IterationCapIsClampedToZeroAndToTheHardCap) {
  std::mt19937_64 rng(32);
  RandomOptions opt;
  QpProblem<10, 20> qp;
  QpSolver<10, 20> s;
  QpSolver<10, 20> reference;
  do {
    random_qp<10, 20>(rng, opt, qp);
    ASSERT_EQ(reference.solve(qp), QpStatus::kOptimal);
  } while (reference.iterations() < 3);
  QpSettings settings;
  settings.max_iterations = -7;  // as 0: no working-set change at all
  EXPECT_EQ(s.solve(qp, settings), QpStatus::kIterationLimit);
  EXPECT_EQ(s.iterations(), 0);
  EXPECT_EQ(s.working_set().size(), 0);
  settings.max_iterations = INT_MAX;  // as 100000; a cap + 1 loop bound must not overflow
  ASSERT_EQ(s.solve(qp, settings), QpStatus::kOptimal);
  EXPECT_EQ(s.iterations(), reference.iterations());
  EXPECT_LE((s.x() - reference.x()).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_EQ((QpSolver<10, 20>::kIterationHardCap), 100000);
}

TEST(QpPaths, EmptyWarmStartRefusesANonConvexHessianLikeAColdSolve) {
  // The warm-start shortcut factors H by Cholesky first: the same refusals as the sweep (singular:
  // ill_conditioned; indefinite or without a positive diagonal: not_convex).
  QpProblem<4, 2> qp;
  qp.g << 1, -2, 0.5, 3;
  qp.lb.setConstant(-1.0);
  qp.ub.setConstant(1.0);
  qp.A << 1, 1, 0, 0, 0, 0, 1, -1;
  qp.lbA.setConstant(-0.5);
  qp.ubA.setConstant(0.5);
  QpWorkingSet<4, 2> empty;
  empty.clear();
  QpSolver<4, 2> s;
  const Eigen::Matrix4d good = Eigen::Vector4d(4, 3, 2, 1).asDiagonal();
  Eigen::Matrix4d indefinite = good;
  indefinite(1, 1) = -3.0;
  Eigen::Matrix4d singular = good;
  singular(2, 2) = 0.0;
  Eigen::Matrix4d no_positive_diagonal = -good;
  const std::pair<Eigen::Matrix4d, QpStatus> cases[] = {{Eigen::Matrix4d::Zero(), QpStatus::kNotConvex},
                                                        {no_positive_diagonal, QpStatus::kNotConvex},
                                                        {indefinite, QpStatus::kNotConvex},
                                                        {singular, QpStatus::kIllConditioned}};
  for (const auto& [h, expected] : cases) {
    qp.H = h;
    EXPECT_EQ(s.solve(qp, empty), expected);
    EXPECT_EQ(s.x(), Eigen::Vector4d::Zero());
    EXPECT_TRUE(std::isnan(s.objective()));
    EXPECT_EQ(s.working_set().size(), 0);
    EXPECT_EQ(s.solve(qp), expected);  // cold: the same answer
  }
  qp.H = good;
  ASSERT_EQ(s.solve(qp, empty), QpStatus::kOptimal);
  EXPECT_LE(kkt(qp, s).worst(), 1e-12);
}

TEST(QpPaths, ShortcutRefinesAnIllConditionedUnconstrainedSolution) {
  // cond(H) = 1e12, no finite bound: the empty warm start takes the Cholesky shortcut and
  // iterative refinement brings the backward error down to rounding level.
  std::mt19937_64 rng(33);
  std::normal_distribution<double> normal(0.0, 1.0);
  QpSolver<8, 0> s;
  QpWorkingSet<8, 0> empty;
  empty.clear();
  for (int k = 0; k < 20; ++k) {
    QpProblem<8, 0> qp;
    qp.H = random_spd<8>(rng, 1e12);
    for (int i = 0; i < 8; ++i) qp.g(i) = normal(rng);
    ASSERT_EQ(s.solve(qp, empty), QpStatus::kOptimal) << k;
    EXPECT_EQ(s.iterations(), 0);
    const Eigen::Matrix<double, 8, 1> residual = qp.H * s.x() + qp.g;
    const double scale = qp.H.lpNorm<Eigen::Infinity>() * s.x().lpNorm<Eigen::Infinity>() +
                         qp.g.lpNorm<Eigen::Infinity>();
    EXPECT_LE(residual.lpNorm<Eigen::Infinity>(), 1e-14 * scale) << k;
    // Forward error within cond(H) x rounding of the closed form -H^-1 g (LDL' by Eigen).
    const Eigen::Matrix<double, 8, 1> closed = -qp.H.ldlt().solve(qp.g);
    EXPECT_LE((s.x() - closed).lpNorm<Eigen::Infinity>(), 1e-3 * closed.lpNorm<Eigen::Infinity>()) << k;
    // objective() is 1/2 x'Hx + g'x at the returned x.
    const double quadratic = 0.5 * s.x().dot(qp.H * s.x());
    const double linear = qp.g.dot(s.x());
    EXPECT_NEAR(s.objective(), quadratic + linear, 1e-9 * (std::fabs(quadratic) + std::fabs(linear)) + 1e-12);
  }
}

TEST(QpPaths, GramRowsFromTheFactorAndFromTheSweepGiveTheSameSolution) {
  // From N = 40 up, a warm start of at most kLazyGramLimit entries takes its Gram rows one by
  // one from the Cholesky factor, a larger one from the sweep's H^-1: both must reach the KKT
  // point of a cold solve, from the same wrong-ish warm starts (the optimal set plus or minus
  // some entries). Below N = 40 every solve past the shortcut takes the sweep.
  std::mt19937_64 rng(37);
  RandomOptions opt;
  opt.rows = RowKind::kCumulative;
  opt.box_on_all = true;
  opt.equality_share = 0.0;
  constexpr int kN = 40;
  constexpr int kM = 40;
  using Solver = QpSolver<kN, kM>;
  QpProblem<kN, kM> qp;
  static Solver cold;  // 230 KB each: not on the stack
  static Solver warm;
  int lazy = 0;
  int swept = 0;
  for (int k = 0; k < 200; ++k) {
    random_qp<kN, kM>(rng, opt, qp);
    // Tight bounds around the feasible point 0 and a far unconstrained minimizer: many active
    // constraints, so both sizes of warm start occur.
    qp.lb.setConstant(-0.1);
    qp.ub.setConstant(0.1);
    qp.lbA.setConstant(-0.3);
    qp.ubA.setConstant(0.3);
    qp.g *= k % 2 == 0 ? 10.0 : 0.1;
    ASSERT_EQ(cold.solve(qp), QpStatus::kOptimal) << k;
    EXPECT_FALSE(cold.inverted_hessian()) << k;  // a cold solve starts empty
    QpWorkingSet<kN, kM> start = cold.working_set();
    std::uniform_int_distribution<int> pick(0, kN + kM - 1);
    for (int flips = 0; flips < 3; ++flips) {
      auto& side = start.side[static_cast<std::size_t>(pick(rng))];
      side = side == QpActive::kInactive ? QpActive::kUpper : QpActive::kInactive;
    }
    ASSERT_EQ(warm.solve(qp, start), QpStatus::kOptimal) << k;
    const bool expect_sweep = start.size() > Solver::kLazyGramLimit;
    EXPECT_EQ(warm.inverted_hessian(), expect_sweep) << k;
    (expect_sweep ? swept : lazy) += 1;
    EXPECT_LE(kkt(qp, warm).worst(), 1e-9) << k;
    EXPECT_LE((warm.x() - cold.x()).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + cold.x().lpNorm<Eigen::Infinity>())) << k;
  }
  EXPECT_GT(lazy, 40);
  EXPECT_GT(swept, 40);
  // Small N: the sweep, also for a cold solve.
  QpProblem<12, 12> small;
  QpSolver<12, 12> s;
  random_qp<12, 12>(rng, opt, small);
  ASSERT_EQ(s.solve(small), QpStatus::kOptimal);
  EXPECT_TRUE(s.inverted_hessian());
  EXPECT_LE(kkt(small, s).worst(), 1e-9);
}

TEST(QpPaths, StatusNameOfAValueOutsideTheEnumerationIsNeverNull) {
  EXPECT_STREQ(to_string(static_cast<QpStatus>(77)), "invalid");
  EXPECT_STREQ(to_string(QpStatus::kInvalid), "invalid");
}

}  // namespace
}  // namespace usv::qp::test
