// A solve whose H is bitwise the last solve's reuses that solve's factors (qp_solver.hpp,
// HessianRecord): the MPC that holds its prediction model poses the same H step after step. The
// truth is a fresh solver on the same problem: the reused factor must give the same bits, and a
// changed H (by one bit, or to an invalid or indefinite one) must never meet a stale factor.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "qp_test_support.hpp"

namespace usv::qp::test {
namespace {

template <int N, int M>
void expect_same_bits(const QpSolver<N, M>& a, const QpSolver<N, M>& b, int k) {
  ASSERT_EQ(a.status(), b.status()) << k;
  EXPECT_EQ(a.iterations(), b.iterations()) << k;
  EXPECT_EQ(std::memcmp(a.x().data(), b.x().data(), sizeof(double) * N), 0) << k;
  EXPECT_EQ(std::memcmp(a.row_multipliers().data(), b.row_multipliers().data(), sizeof(double) * M), 0) << k;
  EXPECT_EQ(std::memcmp(a.bound_multipliers().data(), b.bound_multipliers().data(), sizeof(double) * N), 0) << k;
}

// The MPC's size (N = 60, Gram rows from the Cholesky factor) and a small one (N = 10, the sweep).
template <int N, int M>
void same_h_new_data_gives_a_fresh_solvers_bits(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  RandomOptions opt;
  opt.rows = RowKind::kCumulative;
  QpProblem<N, M> qp;
  QpProblem<N, M> next;
  QpSolver<N, M> reusing;
  int reused = 0;
  for (int k = 0; k < 40; ++k) {
    random_qp<N, M>(rng, opt, qp);
    // Two more problems with this H: new gradient, bounds and rows, warm and cold.
    for (int again = 0; again < 3; ++again) {
      random_qp<N, M>(rng, opt, next);
      next.H = qp.H;
      const QpProblem<N, M>& p = again == 0 ? qp : next;
      const bool warm = again == 2;
      const typename QpSolver<N, M>::WorkingSet ws = reusing.working_set();
      if (warm) reusing.solve(p, ws); else reusing.solve(p);
      EXPECT_EQ(reusing.reused_hessian(), again > 0) << k;
      reused += reusing.reused_hessian() ? 1 : 0;
      QpSolver<N, M> fresh;
      if (warm) fresh.solve(p, ws); else fresh.solve(p);
      EXPECT_FALSE(fresh.reused_hessian());
      expect_same_bits(reusing, fresh, k);
    }
  }
  EXPECT_EQ(reused, 80);
}

TEST(QpHessianReuse, TheSameHessianWithNewDataSolvesAsAFreshSolverDoes) {
  same_h_new_data_gives_a_fresh_solvers_bits<60, 60>(71);
  same_h_new_data_gives_a_fresh_solvers_bits<10, 20>(72);
}

QpProblem<10, 20> random_problem(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  QpProblem<10, 20> qp;
  random_qp<10, 20>(rng, RandomOptions{}, qp);
  return qp;
}

TEST(QpHessianReuse, AHessianThatDiffersInOneBitIsFactoredAgain) {
  const QpProblem<10, 20> qp = random_problem(73);
  QpSolver<10, 20> s;
  ASSERT_EQ(s.solve(qp), QpStatus::kOptimal);
  // The smallest change there is: the last bit of one off-diagonal pair (H stays symmetric).
  QpProblem<10, 20> changed = qp;
  changed.H(3, 7) = std::nextafter(qp.H(3, 7), 1e300);
  changed.H(7, 3) = changed.H(3, 7);
  s.solve(changed);
  EXPECT_FALSE(s.reused_hessian());
  QpSolver<10, 20> fresh;
  fresh.solve(changed);
  expect_same_bits(s, fresh, 0);
  // A different convexity tolerance is a different pivot test: no reuse either.
  QpSettings strict;
  strict.convexity_tol = 1e-3;
  s.solve(changed, strict);
  EXPECT_FALSE(s.reused_hessian());
}

TEST(QpHessianReuse, AnInvalidOrIndefiniteHessianAfterAGoodOneNeverMeetsTheOldFactor) {
  const QpProblem<10, 20> qp = random_problem(74);
  QpSolver<10, 20> s;
  ASSERT_EQ(s.solve(qp), QpStatus::kOptimal);
  QpProblem<10, 20> bad = qp;
  bad.H(2, 2) = std::nan("");
  EXPECT_EQ(s.solve(bad), QpStatus::kInvalid);
  EXPECT_EQ(s.solve(bad), QpStatus::kInvalid);  // not recorded as validated
  QpProblem<10, 20> indefinite = qp;
  indefinite.H(4, 4) = -indefinite.H(4, 4);
  EXPECT_EQ(s.solve(indefinite), QpStatus::kNotConvex);
  EXPECT_EQ(s.solve(indefinite), QpStatus::kNotConvex);  // its failed factor is not reused as good
  EXPECT_TRUE(s.reused_hessian());
  // Back to the first H: not the last one, so factored again.
  ASSERT_EQ(s.solve(qp), QpStatus::kOptimal);
  EXPECT_FALSE(s.reused_hessian());
  QpSolver<10, 20> fresh;
  fresh.solve(qp);
  expect_same_bits(s, fresh, 0);
}

}  // namespace
}  // namespace usv::qp::test
