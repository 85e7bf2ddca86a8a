// Zero heap allocations over thousands of solves (compiled with EIGEN_RUNTIME_NO_MALLOC).
#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "this test must be compiled with EIGEN_RUNTIME_NO_MALLOC"
#endif
#include <gtest/gtest.h>

#include <vector>

#include "alloc_counter.hpp"
#include "qp_test_support.hpp"

namespace usv::qp::test {
namespace {

TEST(AllocCounter, CountsOperatorNewAndMalloc) {
  usv::test::AllocationCounter counter;
  int* volatile p = new int(3);
  delete p;
  EXPECT_GE(counter.allocations(), 1U);
  EXPECT_GE(counter.deallocations(), 1U);
  if (usv::test::malloc_is_counted()) {
    counter.reset();
    void* volatile m = std::malloc(24);
    std::free(m);
    EXPECT_EQ(counter.allocations(), 1U);
  }
}

template <int N, int M>
void solve_many_without_allocation(int problems, int rounds, std::uint64_t seed, const RandomOptions& opt) {
  std::mt19937_64 rng(seed);
  std::vector<QpProblem<N, M>> qps(static_cast<std::size_t>(problems));
  for (auto& qp : qps) random_qp<N, M>(rng, opt, qp);
  // Invalid and non-convex problems too.
  qps[0].g(0) = std::nan("");
  qps[1].H(0, 0) = -5.0;
  auto solver = std::make_unique<QpSolver<N, M>>();
  std::vector<int> optimal(1, 0);
  int count = 0;
  usv::test::AllocationCounter counter;
  Eigen::internal::set_is_malloc_allowed(false);
  for (int round = 0; round < rounds; ++round) {
    for (std::size_t k = 0; k < qps.size(); ++k) {
      const QpStatus st = (k % 2 == 0) ? solver->solve(qps[k]) : solver->solve(qps[k], solver->working_set());
      count += st == QpStatus::kOptimal ? 1 : 0;
    }
  }
  Eigen::internal::set_is_malloc_allowed(true);
  const std::uint64_t allocations = counter.allocations();
  EXPECT_EQ(allocations, 0U) << "N=" << N << " M=" << M;
  EXPECT_EQ(count, rounds * (problems - 2));
}

TEST(QpAlloc, ThousandsOfSolvesAllocateNothing) {
  RandomOptions opt;
  solve_many_without_allocation<5, 8>(200, 5, 1, opt);
  solve_many_without_allocation<30, 40>(100, 3, 2, opt);
  opt.rows = RowKind::kCumulative;
  opt.box_on_all = true;
  opt.equality_share = 0.0;
  solve_many_without_allocation<21, 21>(500, 4, 3, opt);
  solve_many_without_allocation<21, 35>(200, 2, 4, opt);
}

}  // namespace
}  // namespace usv::qp::test
