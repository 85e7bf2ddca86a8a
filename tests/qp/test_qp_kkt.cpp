// KKT conditions on thousands of seeded random strictly convex QPs of several shapes.
#include <gtest/gtest.h>

#include "qp_test_support.hpp"

namespace usv::qp::test {
namespace {

struct ShapeStats {
  int solves = 0;
  int optimal = 0;
  double worst = 0.0;
  int max_iterations = 0;
};

template <int N, int M>
ShapeStats run_shape(int count, std::uint64_t seed, const RandomOptions& opt, bool warm_chain) {
  std::mt19937_64 rng(seed);
  auto qp = std::make_unique<QpProblem<N, M>>();
  auto solver = std::make_unique<QpSolver<N, M>>();
  ShapeStats stats;
  for (int k = 0; k < count; ++k) {
    random_qp<N, M>(rng, opt, *qp);
    const QpStatus st = warm_chain && k > 0 ? solver->solve(*qp, solver->working_set()) : solver->solve(*qp);
    ++stats.solves;
    EXPECT_EQ(st, QpStatus::kOptimal) << "N=" << N << " M=" << M << " k=" << k;
    if (st != QpStatus::kOptimal) continue;
    ++stats.optimal;
    const KktReport rep = kkt(*qp, *solver);
    stats.worst = std::max(stats.worst, rep.worst());
    stats.max_iterations = std::max(stats.max_iterations, solver->iterations());
    EXPECT_LE(rep.worst(), 1e-8) << "N=" << N << " M=" << M << " k=" << k << " stat=" << rep.stationarity
                                 << " primal=" << rep.primal << " dual=" << rep.dual
                                 << " comp=" << rep.complementarity;
  }
  return stats;
}

TEST(QpKkt, SmallDenseShapesSatisfyKkt) {
  RandomOptions opt;
  const ShapeStats a = run_shape<2, 0>(500, 11, opt, false);
  const ShapeStats b = run_shape<2, 3>(500, 12, opt, false);
  const ShapeStats c = run_shape<5, 8>(1000, 13, opt, false);
  const ShapeStats d = run_shape<10, 20>(800, 14, opt, false);
  EXPECT_EQ(a.optimal + b.optimal + c.optimal + d.optimal, 2800);
}

TEST(QpKkt, MpcShapedCumulativeRowsSatisfyKkt) {
  RandomOptions opt;
  opt.rows = RowKind::kCumulative;
  opt.box_on_all = true;
  opt.equality_share = 0.0;
  const ShapeStats a = run_shape<21, 21>(600, 21, opt, false);
  const ShapeStats b = run_shape<21, 21>(400, 22, opt, true);
  EXPECT_EQ(a.optimal + b.optimal, 1000);
}

TEST(QpKkt, MediumAndLargeShapesSatisfyKkt) {
  RandomOptions opt;
  const ShapeStats a = run_shape<21, 35>(300, 31, opt, false);
  const ShapeStats b = run_shape<30, 60>(100, 32, opt, false);
  const ShapeStats c = run_shape<60, 0>(100, 33, opt, false);
  opt.equality_share = 0.02;
  const ShapeStats d = run_shape<60, 120>(30, 34, opt, false);
  EXPECT_EQ(a.optimal + b.optimal + c.optimal + d.optimal, 530);
}

TEST(QpKkt, WarmChainsOfRandomProblemsSatisfyKkt) {
  RandomOptions opt;
  const ShapeStats a = run_shape<5, 8>(500, 41, opt, true);
  const ShapeStats b = run_shape<10, 20>(500, 42, opt, true);
  EXPECT_EQ(a.optimal + b.optimal, 1000);
}

}  // namespace
}  // namespace usv::qp::test
