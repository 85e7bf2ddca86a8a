// Degenerate and edge cases, warm starts, iteration cap, invalid input.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "qp_test_support.hpp"

namespace usv::qp::test {
namespace {

using Qp4 = QpProblem<4, 3>;
using Solver4 = QpSolver<4, 3>;

Qp4 simple_qp() {
  Qp4 qp;
  qp.H << 4, 1, 0, 0, 1, 3, 0.5, 0, 0, 0.5, 2, 0.2, 0, 0, 0.2, 1;
  qp.g << -1, 2, -0.5, 0.25;
  qp.lb.setConstant(-10.0);
  qp.ub.setConstant(10.0);
  qp.A.setZero();
  qp.lbA.setConstant(-kInf);
  qp.ubA.setConstant(kInf);
  return qp;
}

TEST(QpEdge, UnconstrainedOptimumInsideBoxNeedsNoIteration) {
  const Qp4 qp = simple_qp();
  Solver4 s;
  ASSERT_EQ(s.solve(qp), QpStatus::kOptimal);
  const Eigen::Vector4d expect = -qp.H.ldlt().solve(qp.g);
  EXPECT_LE((s.x() - expect).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_EQ(s.iterations(), 0);
  EXPECT_EQ(s.working_set().size(), 0);
  EXPECT_EQ(s.bound_multipliers().lpNorm<Eigen::Infinity>(), 0.0);
  EXPECT_NEAR(s.objective(), 0.5 * expect.dot(qp.H * expect) + qp.g.dot(expect), 1e-12);
}

TEST(QpEdge, EmptyWarmStartTakesTheUnconstrainedShortcutWhenItIsFeasible) {
  // An empty warm working set tries the unconstrained minimizer by Cholesky first; a stale
  // non-empty one goes through the dual iterations. Both must give the same solution.
  const Qp4 qp = simple_qp();
  const Eigen::Vector4d expect = -qp.H.ldlt().solve(qp.g);
  Solver4::WorkingSet empty;
  empty.clear();
  Solver4::WorkingSet stale = empty;
  stale.side[0] = QpActive::kUpper;
  stale.side[2] = QpActive::kLower;
  for (const Solver4::WorkingSet& warm : {empty, stale}) {
    Solver4 s;
    ASSERT_EQ(s.solve(qp, warm), QpStatus::kOptimal);
    EXPECT_LE((s.x() - expect).lpNorm<Eigen::Infinity>(), 1e-12);
    EXPECT_EQ(s.working_set().size(), 0);
    EXPECT_EQ(s.bound_multipliers().lpNorm<Eigen::Infinity>(), 0.0);
    EXPECT_NEAR(s.objective(), 0.5 * expect.dot(qp.H * expect) + qp.g.dot(expect), 1e-12);
  }
  Solver4 s;
  // A bound cutting the minimizer off by less than primal_tol counts as satisfied ...
  Qp4 tight = qp;
  tight.ub(0) = expect(0) - 0.5e-9;
  ASSERT_EQ(s.solve(tight, empty), QpStatus::kOptimal);
  EXPECT_EQ(s.working_set().size(), 0);
  // ... by more, the shortcut falls through to the dual method and the bound becomes active.
  tight.ub(0) = expect(0) - 1e-6;
  ASSERT_EQ(s.solve(tight, empty), QpStatus::kOptimal);
  EXPECT_EQ(s.working_set().size(), 1);
  EXPECT_NEAR(s.x()(0), tight.ub(0), 1e-12);
  EXPECT_GT(s.bound_multipliers()(0), 0.0);
  // Not convex is reported by the shortcut's factorization as by the sweep's.
  Qp4 indefinite = qp;
  indefinite.H(3, 3) = -1.0;
  EXPECT_EQ(s.solve(indefinite, empty), QpStatus::kNotConvex);
  EXPECT_EQ(s.solve(indefinite), QpStatus::kNotConvex);
}

TEST(QpEdge, EveryBoundActiveGivesTheClampedCorner) {
  Qp4 qp = simple_qp();
  qp.H = Eigen::Matrix4d::Identity();
  qp.g << -100, 100, -100, 100;
  qp.lb.setConstant(-1.0);
  qp.ub.setConstant(1.0);
  Solver4 s;
  ASSERT_EQ(s.solve(qp), QpStatus::kOptimal);
  EXPECT_EQ(s.x(), Eigen::Vector4d(1, -1, 1, -1));
  EXPECT_EQ(s.working_set().size(), 4);
  EXPECT_EQ(s.working_set().side[0], QpActive::kUpper);
  EXPECT_EQ(s.working_set().side[1], QpActive::kLower);
  EXPECT_NEAR(s.bound_multipliers()(0), 99.0, 1e-12);
  EXPECT_NEAR(s.bound_multipliers()(1), -99.0, 1e-12);
  EXPECT_LE(kkt(qp, s).worst(), 1e-12);
}

TEST(QpEdge, DuplicatedAndRedundantRowsDoNotChangeTheOptimum) {
  // Reference: one row x0 + x1 <= -1.
  QpProblem<4, 1> one;
  Qp4 base = simple_qp();
  one.H = base.H;
  one.g = base.g;
  one.lb = base.lb;
  one.ub = base.ub;
  one.A << 1, 1, 0, 0;
  one.lbA << -kInf;
  one.ubA << -1.0;
  QpSolver<4, 1> s1;
  ASSERT_EQ(s1.solve(one), QpStatus::kOptimal);
  // The same row twice plus a redundant, implied row 2 x0 + 2 x1 <= -2.
  Qp4 dup = base;
  dup.A << 1, 1, 0, 0, 1, 1, 0, 0, 2, 2, 0, 0;
  dup.lbA << -kInf, -kInf, -kInf;
  dup.ubA << -1.0, -1.0, -2.0;
  Solver4 s;
  ASSERT_EQ(s.solve(dup), QpStatus::kOptimal);
  EXPECT_LE((s.x() - s1.x()).lpNorm<Eigen::Infinity>(), 1e-10);
  EXPECT_LE(kkt(dup, s).worst(), 1e-10);
  // Only one of the three parallel rows can be in the working set.
  int rows_active = 0;
  for (int r = 0; r < 3; ++r) rows_active += s.working_set().side[static_cast<std::size_t>(4 + r)] != QpActive::kInactive;
  EXPECT_EQ(rows_active, 1);
}

TEST(QpEdge, EqualityRowsHoldExactly) {
  Qp4 qp = simple_qp();
  qp.A << 1, 1, 1, 1, 1, -1, 0, 0, 0, 0, 0, 0;
  qp.lbA << 2.0, 0.5, -kInf;
  qp.ubA << 2.0, 0.5, kInf;
  Solver4 s;
  ASSERT_EQ(s.solve(qp), QpStatus::kOptimal);
  EXPECT_NEAR(qp.A.row(0).dot(s.x()), 2.0, 1e-12);
  EXPECT_NEAR(qp.A.row(1).dot(s.x()), 0.5, 1e-12);
  EXPECT_EQ(s.working_set().side[4], QpActive::kEquality);
  EXPECT_EQ(s.working_set().side[5], QpActive::kEquality);
  // Independent check: the equality-constrained KKT system.
  Eigen::Matrix<double, 6, 6> k = Eigen::Matrix<double, 6, 6>::Zero();
  k.topLeftCorner<4, 4>() = qp.H;
  k.block<4, 2>(0, 4) = qp.A.topRows<2>().transpose();
  k.block<2, 4>(4, 0) = qp.A.topRows<2>();
  Eigen::Matrix<double, 6, 1> rhs;
  rhs << -qp.g, 2.0, 0.5;
  const Eigen::Matrix<double, 6, 1> sol = k.fullPivLu().solve(rhs);
  EXPECT_LE((s.x() - sol.head<4>()).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_NEAR(s.row_multipliers()(0), sol(4), 1e-10);
}

TEST(QpEdge, InfiniteBoundsEverywhereIsUnconstrained) {
  Qp4 qp = simple_qp();
  qp.lb.setConstant(-kInf);
  qp.ub.setConstant(kInf);
  qp.A.setRandom();
  Solver4 s;
  ASSERT_EQ(s.solve(qp), QpStatus::kOptimal);
  EXPECT_LE((s.x() + qp.H.ldlt().solve(qp.g)).lpNorm<Eigen::Infinity>(), 1e-12);
  // One-sided bounds: only the finite side can become active.
  qp.ub(0) = -1.0;
  qp.lb(1) = 5.0;
  ASSERT_EQ(s.solve(qp), QpStatus::kOptimal);
  EXPECT_DOUBLE_EQ(s.x()(0), -1.0);
  EXPECT_DOUBLE_EQ(s.x()(1), 5.0);
  EXPECT_LE(kkt(qp, s).worst(), 1e-12);
}

TEST(QpEdge, PrimalInfeasibleSetReturnsInfeasibleQuickly) {
  Qp4 qp = simple_qp();
  qp.lb.setConstant(-1.0);
  qp.ub.setConstant(1.0);
  qp.A << 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0;
  qp.lbA << 3.0, -kInf, -kInf;  // x0 + x1 >= 3 but x0, x1 <= 1
  qp.ubA << kInf, kInf, kInf;
  Solver4 s;
  QpSettings settings;
  settings.max_iterations = 100000;
  EXPECT_EQ(s.solve(qp, settings), QpStatus::kInfeasible);
  EXPECT_LE(s.iterations(), 8);
  // Contradicting equalities.
  qp.A << 1, 1, 0, 0, 1, 1, 0, 0, 0, 0, 0, 0;
  qp.lbA << 0.5, 0.25, -kInf;
  qp.ubA << 0.5, 0.25, kInf;
  EXPECT_EQ(s.solve(qp, settings), QpStatus::kInfeasible);
  EXPECT_LE(s.iterations(), 8);
  // A zero row whose bounds exclude zero.
  qp.A.setZero();
  qp.lbA << 1.0, -kInf, -kInf;
  qp.ubA << 2.0, kInf, kInf;
  EXPECT_EQ(s.solve(qp, settings), QpStatus::kInfeasible);
}

TEST(QpEdge, RandomInfeasibleProblemsAreDetected) {
  std::mt19937_64 rng(7);
  RandomOptions opt;
  QpProblem<6, 6> qp;
  QpSolver<6, 6> s;
  for (int k = 0; k < 300; ++k) {
    random_qp<6, 6>(rng, opt, qp);
    // Row 0 and row 1 become opposite half-spaces that do not meet.
    qp.A.row(1) = -qp.A.row(0);
    qp.lbA(0) = 1.0;
    qp.ubA(0) = kInf;
    qp.lbA(1) = 0.0;
    qp.ubA(1) = kInf;  // -a x >= 0 -> a x <= 0 < 1
    EXPECT_EQ(s.solve(qp), QpStatus::kInfeasible) << k;
    EXPECT_LE(s.iterations(), 100);
  }
}

TEST(QpEdge, IllConditionedHessianStillSolves) {
  std::mt19937_64 rng(99);
  RandomOptions opt;
  opt.h_condition = 1e8;
  QpProblem<8, 6> qp;
  QpSolver<8, 6> s;
  for (int k = 0; k < 200; ++k) {
    random_qp<8, 6>(rng, opt, qp);
    ASSERT_EQ(s.solve(qp), QpStatus::kOptimal) << k;
    const KktReport rep = kkt(qp, s);
    EXPECT_LE(rep.stationarity, 1e-8) << k;
    EXPECT_LE(rep.primal, 1e-8) << k;
    EXPECT_LE(rep.dual, 1e-8) << k;
    EXPECT_LE(rep.complementarity, 1e-8) << k;
  }
}

TEST(QpEdge, IndefiniteHessianIsNotConvexSingularIsIllConditioned) {
  Qp4 qp = simple_qp();
  qp.H(3, 3) = -1.0;
  Solver4 s;
  EXPECT_EQ(s.solve(qp), QpStatus::kNotConvex);
  qp.H.setZero();  // no positive diagonal entry
  EXPECT_EQ(s.solve(qp), QpStatus::kNotConvex);
  qp.H = Eigen::Matrix4d::Identity();
  qp.H(2, 2) = 0.0;  // positive semidefinite, singular
  EXPECT_EQ(s.solve(qp), QpStatus::kIllConditioned);
  EXPECT_TRUE(std::isnan(s.objective()));
  EXPECT_EQ(s.x(), Eigen::Vector4d::Zero());
}

TEST(QpEdge, WarmStartFromOptimalWorkingSetReturnsWithinOneIteration) {
  std::mt19937_64 rng(5);
  RandomOptions opt;
  QpProblem<10, 12> qp;
  QpSolver<10, 12> cold;
  QpSolver<10, 12> warm;
  int nontrivial = 0;
  for (int k = 0; k < 300; ++k) {
    random_qp<10, 12>(rng, opt, qp);
    ASSERT_EQ(cold.solve(qp), QpStatus::kOptimal);
    nontrivial += cold.iterations() > 2;
    ASSERT_EQ(warm.solve(qp, cold.working_set()), QpStatus::kOptimal);
    EXPECT_LE(warm.iterations(), 1) << k;
    EXPECT_LE((warm.x() - cold.x()).lpNorm<Eigen::Infinity>(), 1e-9) << k;
  }
  EXPECT_GT(nontrivial, 100);
}

TEST(QpEdge, WarmStartFromWrongWorkingSetIsStillOptimal) {
  std::mt19937_64 rng(6);
  std::uniform_int_distribution<int> pick(-1, 2);
  RandomOptions opt;
  QpProblem<10, 12> qp;
  QpSolver<10, 12> cold;
  QpSolver<10, 12> warm;
  for (int k = 0; k < 300; ++k) {
    random_qp<10, 12>(rng, opt, qp);
    ASSERT_EQ(cold.solve(qp), QpStatus::kOptimal);
    QpWorkingSet<10, 12> wrong;
    for (auto& side : wrong.side) side = static_cast<QpActive>(pick(rng));  // random, often inconsistent
    ASSERT_EQ(warm.solve(qp, wrong), QpStatus::kOptimal) << k;
    EXPECT_LE((warm.x() - cold.x()).lpNorm<Eigen::Infinity>(), 1e-9) << k;
    EXPECT_LE(kkt(qp, warm).worst(), 1e-9) << k;
  }
}

TEST(QpEdge, IterationCapStopsWithTheLastIterate) {
  std::mt19937_64 rng(8);
  RandomOptions opt;
  QpProblem<10, 20> qp;
  QpSolver<10, 20> s;
  QpSettings settings;
  settings.max_iterations = 2;
  int capped = 0;
  for (int k = 0; k < 100; ++k) {
    random_qp<10, 20>(rng, opt, qp);
    const QpStatus st = s.solve(qp, settings);
    if (st == QpStatus::kOptimal) {
      EXPECT_LE(s.iterations(), 2);
      continue;
    }
    ASSERT_EQ(st, QpStatus::kIterationLimit);
    ++capped;
    EXPECT_EQ(s.iterations(), 2);
    EXPECT_FALSE(s.cycle_detected());
    EXPECT_TRUE(s.x().allFinite());
    EXPECT_TRUE(std::isfinite(s.objective()));
    EXPECT_LE(s.working_set().size(), 2);
    // The last iterate is dual feasible: stationarity holds with the reported multipliers.
    EXPECT_LE(kkt(qp, s).stationarity, 1e-9);
    EXPECT_LE(kkt(qp, s).dual, 1e-12);
  }
  EXPECT_GT(capped, 50);
  settings.max_iterations = 0;
  random_qp<10, 20>(rng, opt, qp);
  EXPECT_EQ(s.solve(qp, settings), QpStatus::kIterationLimit);
  EXPECT_EQ(s.iterations(), 0);
}

TEST(QpEdge, InvalidInputIsReportedWithoutAllocation) {
  Solver4 s;
  const Qp4 good = simple_qp();
  Qp4 bad = good;
  usv::test::AllocationCounter counter;
  bad.lb(2) = 1.0;
  bad.ub(2) = 0.0;
  const QpStatus lb_gt_ub = s.solve(bad);
  bad = good;
  bad.H(1, 2) = std::nan("");
  const QpStatus nan_h = s.solve(bad);
  bad = good;
  bad.g(3) = std::nan("");
  const QpStatus nan_g = s.solve(bad);
  bad = good;
  bad.A(0, 0) = kInf;
  const QpStatus inf_a = s.solve(bad);
  bad = good;
  bad.lbA(1) = std::nan("");
  const QpStatus nan_row_bound = s.solve(bad);
  bad = good;
  bad.lbA(1) = 2.0;
  bad.ubA(1) = 1.0;
  const QpStatus row_lo_gt_hi = s.solve(bad);
  bad = good;
  bad.lb(0) = kInf;
  const QpStatus lb_plus_inf = s.solve(bad);
  const std::uint64_t allocations = counter.allocations();
  EXPECT_EQ(lb_gt_ub, QpStatus::kInvalid);
  EXPECT_EQ(nan_h, QpStatus::kInvalid);
  EXPECT_EQ(nan_g, QpStatus::kInvalid);
  EXPECT_EQ(inf_a, QpStatus::kInvalid);
  EXPECT_EQ(nan_row_bound, QpStatus::kInvalid);
  EXPECT_EQ(row_lo_gt_hi, QpStatus::kInvalid);
  EXPECT_EQ(lb_plus_inf, QpStatus::kInvalid);
  EXPECT_EQ(allocations, 0U);
  EXPECT_EQ(s.working_set().size(), 0);
  EXPECT_TRUE(std::isnan(s.objective()));
  // The workspace is fully usable afterwards.
  EXPECT_EQ(s.solve(good), QpStatus::kOptimal);
}

TEST(QpEdge, StatusNamesAreTheDocumentedWords) {
  EXPECT_STREQ(to_string(QpStatus::kOptimal), "optimal");
  EXPECT_STREQ(to_string(QpStatus::kInfeasible), "infeasible");
  EXPECT_STREQ(to_string(QpStatus::kIterationLimit), "iteration_limit");
  EXPECT_STREQ(to_string(QpStatus::kNotConvex), "not_convex");
  EXPECT_STREQ(to_string(QpStatus::kInvalid), "invalid");
  EXPECT_STREQ(to_string(QpStatus::kIllConditioned), "ill_conditioned");
}

TEST(QpEdge, SingleVariableAndNoRowsWork) {
  QpProblem<1, 0> qp;
  qp.H << 2.0;
  qp.g << -10.0;
  qp.lb << -1.0;
  qp.ub << 3.0;
  QpSolver<1, 0> s;
  ASSERT_EQ(s.solve(qp), QpStatus::kOptimal);
  EXPECT_DOUBLE_EQ(s.x()(0), 3.0);
  EXPECT_NEAR(s.bound_multipliers()(0), 4.0, 1e-12);
}

}  // namespace
}  // namespace usv::qp::test
