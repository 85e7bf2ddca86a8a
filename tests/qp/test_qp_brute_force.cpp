// Against brute force: tiny QPs (N <= 5, up to 8 finite constraints), every active set enumerated.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <vector>

#include "qp_test_support.hpp"

namespace usv::qp::test {
namespace {

struct Constraint {
  Eigen::VectorXd a;
  double lo;
  double hi;
};

// Enumerates every assignment inactive / lower / upper of the finite constraints, solves the
// equality-constrained KKT system of each, and keeps the feasible, dual-feasible point of
// lowest objective. Returns false when none exists.
bool brute_force(const Eigen::MatrixXd& h, const Eigen::VectorXd& g, const std::vector<Constraint>& cons,
                 Eigen::VectorXd& best_x) {
  const int n = static_cast<int>(g.size());
  const int nc = static_cast<int>(cons.size());
  int combos = 1;
  for (int i = 0; i < nc; ++i) combos *= 3;
  double best = std::numeric_limits<double>::infinity();
  for (int code = 0; code < combos; ++code) {
    std::vector<int> act;
    std::vector<double> rhs;
    std::vector<int> side;
    int c = code;
    bool skip = false;
    for (int i = 0; i < nc; ++i) {
      const int s = c % 3;
      c /= 3;
      if (s == 0) continue;
      const double b = s == 1 ? cons[static_cast<std::size_t>(i)].lo : cons[static_cast<std::size_t>(i)].hi;
      if (!std::isfinite(b)) skip = true;
      act.push_back(i);
      rhs.push_back(b);
      side.push_back(s);
    }
    if (skip || static_cast<int>(act.size()) > n) continue;
    const int k = static_cast<int>(act.size());
    Eigen::MatrixXd kkt_m = Eigen::MatrixXd::Zero(n + k, n + k);
    Eigen::VectorXd r(n + k);
    kkt_m.topLeftCorner(n, n) = h;
    r.head(n) = -g;
    for (int q = 0; q < k; ++q) {
      const Eigen::VectorXd& a = cons[static_cast<std::size_t>(act[static_cast<std::size_t>(q)])].a;
      kkt_m.block(0, n + q, n, 1) = a;
      kkt_m.block(n + q, 0, 1, n) = a.transpose();
      r(n + q) = rhs[static_cast<std::size_t>(q)];
    }
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(kkt_m);
    if (lu.rank() < n + k) continue;
    const Eigen::VectorXd sol = lu.solve(r);
    const Eigen::VectorXd x = sol.head(n);
    bool ok = true;
    for (int i = 0; i < nc && ok; ++i) {
      const double v = cons[static_cast<std::size_t>(i)].a.dot(x);
      ok = v <= cons[static_cast<std::size_t>(i)].hi + 1e-9 && v >= cons[static_cast<std::size_t>(i)].lo - 1e-9;
    }
    // KKT sign: H x + g + sum lam a = 0 -> lam >= 0 at upper, <= 0 at lower.
    for (int q = 0; q < k && ok; ++q) {
      const double lam = sol(n + q);
      const Constraint& cq = cons[static_cast<std::size_t>(act[static_cast<std::size_t>(q)])];
      if (cq.lo == cq.hi) continue;
      ok = side[static_cast<std::size_t>(q)] == 2 ? lam >= -1e-9 : lam <= 1e-9;
    }
    if (!ok) continue;
    const double obj = 0.5 * x.dot(h * x) + g.dot(x);
    if (obj < best) {
      best = obj;
      best_x = x;
    }
  }
  return std::isfinite(best);
}

template <int N, int M>
void compare_with_brute_force(int count, std::uint64_t seed, double infinite_share) {
  std::mt19937_64 rng(seed);
  RandomOptions opt;
  opt.infinite_share = infinite_share;
  opt.equality_share = 0.1;
  QpProblem<N, M> qp;
  QpSolver<N, M> solver;
  int compared = 0;
  for (int k = 0; k < count; ++k) {
    random_qp<N, M>(rng, opt, qp);
    std::vector<Constraint> cons;
    for (int i = 0; i < N; ++i) {
      if (!std::isfinite(qp.lb(i)) && !std::isfinite(qp.ub(i))) continue;
      cons.push_back({Eigen::VectorXd::Unit(N, i), qp.lb(i), qp.ub(i)});
    }
    for (int r = 0; r < M; ++r) {
      if (!std::isfinite(qp.lbA(r)) && !std::isfinite(qp.ubA(r))) continue;
      cons.push_back({qp.A.row(r).transpose(), qp.lbA(r), qp.ubA(r)});
    }
    ASSERT_LE(cons.size(), 8U);
    Eigen::VectorXd ref;
    ASSERT_TRUE(brute_force(qp.H, qp.g, cons, ref)) << "k=" << k;
    ASSERT_EQ(solver.solve(qp), QpStatus::kOptimal) << "k=" << k;
    const double diff = (solver.x() - Eigen::Matrix<double, N, 1>(ref)).template lpNorm<Eigen::Infinity>();
    EXPECT_LE(diff, 1e-7 * (1.0 + ref.template lpNorm<Eigen::Infinity>())) << "k=" << k;
    ++compared;
  }
  EXPECT_EQ(compared, count);
}

TEST(QpBruteForce, TwoVariablesAllActiveSetsAgree) { compare_with_brute_force<2, 4>(300, 101, 0.2); }
TEST(QpBruteForce, ThreeVariablesAllActiveSetsAgree) { compare_with_brute_force<3, 5>(300, 102, 0.2); }
TEST(QpBruteForce, FourVariablesAllActiveSetsAgree) { compare_with_brute_force<4, 4>(200, 103, 0.2); }
TEST(QpBruteForce, FiveVariablesAllActiveSetsAgree) { compare_with_brute_force<5, 3>(200, 104, 0.3); }

}  // namespace
}  // namespace usv::qp::test
