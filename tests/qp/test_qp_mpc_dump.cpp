// Every QP of a closed-loop MPC run: the case-1 article-variant dump of usv-sim (--dump-qp, written
// by the CTest fixture QpMpcDumpGenerate before this test; docs/qp.md). Each QP is solved cold and
// warm (from the previous QP of the same vessel). Checked against independent truths:
//  - `optimal` means every bound and row holds within primal_tol at the returned x (A x in long
//    double, not the solver's recursion);
//  - no positive definite Hessian is reported not_convex: positive definiteness by a Cholesky
//    factor in quadruple precision (x86-64 __float128, or a 113-bit long double), whose pivots are
//    accurate to ~N 1e-34 cond(H) at these conditions (<= 1.8e17);
// and the run does meet Hessians near the limit of double precision, which alone are
// ill_conditioned. The dump follows the closed loop, so it changes with the solver; the QPs of
// the defects as found (follower2's QPs 123-125 of the dump before the fix) are kept in
// tests/qp/data/ and checked exactly by the second test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "qp/qp_solver.hpp"
#include "qp_io.hpp"

namespace usv::qp {
namespace {

#if defined(__x86_64__)
__extension__ typedef __float128 Quad;
#elif __LDBL_MANT_DIG__ >= 113
typedef long double Quad;
#else
#error "test_qp_mpc_dump.cpp needs a quadruple-precision type"
#endif

constexpr int kN = 21;  // QihMpc<7, 7>: 3 inputs x 7 steps
constexpr int kVessels = 3;
using Problem = QpProblem<kN, kN>;

/// Positive definite: every pivot of a quadruple-precision Cholesky factor of H is positive;
/// `ratio` is the smallest pivot over the largest diagonal entry.
bool positive_definite(const Problem& qp, double& ratio) {
  double max_diag = 0.0;
  for (int i = 0; i < kN; ++i) max_diag = std::max(max_diag, qp.H(i, i));
  ratio = 1.0;
  Quad l[kN][kN] = {};
  for (int j = 0; j < kN; ++j) {
    Quad d = static_cast<Quad>(qp.H(j, j));
    for (int k = 0; k < j; ++k) d -= l[j][k] * l[j][k];
    if (!(d > 0)) return false;
    ratio = std::min(ratio, static_cast<double>(d) / max_diag);
    // sqrt by Newton from the double root: quadratic convergence, 4 steps reach 1e-34.
    Quad r = static_cast<Quad>(std::sqrt(static_cast<double>(d)));
    for (int it = 0; it < 4; ++it) r = static_cast<Quad>(0.5) * (r + d / r);
    l[j][j] = r;
    for (int i = j + 1; i < kN; ++i) {
      Quad s = static_cast<Quad>(qp.H(i, j));
      for (int k = 0; k < j; ++k) s -= l[i][k] * l[j][k];
      l[i][j] = s / r;
    }
  }
  return true;
}

/// Largest violation of a bound or row at x, rows summed in long double.
double violation(const Problem& qp, const Eigen::Matrix<double, kN, 1>& x) {
  double worst = 0.0;
  for (int i = 0; i < kN; ++i) worst = std::max({worst, x(i) - qp.ub(i), qp.lb(i) - x(i)});
  for (int r = 0; r < kN; ++r) {
    long double ax = 0.0L;
    for (int j = 0; j < kN; ++j) ax += static_cast<long double>(qp.A(r, j)) * static_cast<long double>(x(j));
    const double v = static_cast<double>(ax);
    worst = std::max({worst, v - qp.ubA(r), qp.lbA(r) - v});
  }
  return worst;
}

TEST(QpMpcDump, CaseOneArticleOptimalIsFeasibleAndNoPositiveDefiniteHessianIsNotConvex) {
  std::ifstream in(USV_QP_MPC_DUMP);
  ASSERT_TRUE(in) << "no dump at " << USV_QP_MPC_DUMP << " (the fixture QpMpcDumpGenerate writes it)";
  std::vector<qp_io::QpRecord> records;
  std::string error;
  ASSERT_TRUE(qp_io::read_qp_text(in, records, error)) << error;
  ASSERT_EQ(records.size(), 3003u) << "1001 steps of three vessels (leader, follower1, follower2 each step)";
  auto qp = std::make_unique<Problem>();
  auto cold = std::make_unique<QpSolver<kN, kN>>();
  std::vector<std::unique_ptr<QpSolver<kN, kN>>> warm;
  for (int v = 0; v < kVessels; ++v) warm.push_back(std::make_unique<QpSolver<kN, kN>>());
  const QpSettings settings;
  int positive_definite_count = 0;
  int beyond_double = 0;
  int ill_conditioned_elsewhere = 0;
  int optimal = 0;
  std::vector<std::string> not_optimal;
  for (std::size_t k = 0; k < records.size(); ++k) {
    ASSERT_EQ(records[k].n, kN);
    ASSERT_EQ(records[k].m, kN);
    qp_io::to_problem(records[k], *qp);
    const int vessel = static_cast<int>(k % kVessels);
    double ratio = 0.0;
    const bool pd = positive_definite(*qp, ratio);
    positive_definite_count += pd ? 1 : 0;
    const bool near_limit = ratio < 1e-12;
    beyond_double += near_limit ? 1 : 0;
    QpSolver<kN, kN>& w = *warm[static_cast<std::size_t>(vessel)];
    const QpStatus statuses[] = {cold->solve(*qp, settings), w.solve(*qp, w.working_set(), settings)};
    const QpSolver<kN, kN>* solvers[] = {cold.get(), &w};
    for (int which = 0; which < 2; ++which) {
      const QpStatus st = statuses[which];
      const char* how = which == 0 ? "cold" : "warm";
      const std::string where = "QP " + std::to_string(k / kVessels) + " of vessel " + std::to_string(vessel) + " " + how;
      if (pd) {
        EXPECT_NE(st, QpStatus::kNotConvex) << where;
      }
      if (st == QpStatus::kIllConditioned && !near_limit) ++ill_conditioned_elsewhere;
      if (st == QpStatus::kOptimal) {
        ++optimal;
        EXPECT_LE(violation(*qp, solvers[which]->x()), settings.primal_tol) << where;
      } else {
        not_optimal.push_back(where + ": " + to_string(st));
      }
    }
  }
  EXPECT_EQ(positive_definite_count, 3003) << "every condensed Hessian of the run is positive definite";
  // The run meets Hessians beyond double precision (the reason for this test), and every refusal
  // is of one: ill_conditioned only where the smallest pivot is below 1e-12 max diag(H).
  EXPECT_GE(beyond_double, 1) << "no Hessian near the limit of double precision: the run changed";
  EXPECT_EQ(ill_conditioned_elsewhere, 0);
  // The rest are the cycle guard on badly scaled QPs (docs/qp.md, limits): a handful.
  EXPECT_LE(not_optimal.size(), 8u);
  for (const std::string& s : not_optimal) std::printf("%s\n", s.c_str());
  std::printf("%d of %d solves optimal, %d positive definite Hessians, %d beyond double precision\n", optimal,
              2 * 3003, positive_definite_count, beyond_double);
}

TEST(QpMpcDump, TheQpsOfTheDefectsAsFoundAreOptimalFeasibleAndIllConditioned) {
  // Follower2 at t = 12.3, 12.4, 12.5 s: QP 123 (cond 2e7, |g| 5.5e11) came back optimal with a
  // bound violated by 1.39e-6; 124 and 125 (cond 1.7e17 and 3e14, smallest eigenvalue 2) not_convex.
  std::ifstream in(USV_QP_DEFECT_FILE);
  std::vector<qp_io::QpRecord> records;
  std::string error;
  ASSERT_TRUE(qp_io::read_qp_text(in, records, error)) << error << " " << USV_QP_DEFECT_FILE;
  ASSERT_EQ(records.size(), 3u);
  auto qp = std::make_unique<Problem>();
  auto s = std::make_unique<QpSolver<kN, kN>>();
  const QpStatus expected[] = {QpStatus::kOptimal, QpStatus::kIllConditioned, QpStatus::kIllConditioned};
  for (int k = 0; k < 3; ++k) {
    qp_io::to_problem(records[static_cast<std::size_t>(k)], *qp);
    double ratio = 0.0;
    EXPECT_TRUE(positive_definite(*qp, ratio)) << k;
    EXPECT_EQ(s->solve(*qp), expected[k]) << "QP " << 123 + k;
    if (s->status() == QpStatus::kOptimal) {
      EXPECT_LE(violation(*qp, s->x()), QpSettings{}.primal_tol);
    }
  }
}

}  // namespace
}  // namespace usv::qp
