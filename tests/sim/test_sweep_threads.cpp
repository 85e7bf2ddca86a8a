// The sweep's parallel runner (the project's only threads): the results do not depend on the
// number of threads, and under the tsan preset ThreadSanitizer watches the workers for races.
#include <gtest/gtest.h>

#include "scenario.hpp"
#include "sweep.hpp"

namespace usv::sim {
namespace {

TEST(SweepThreads, ResultsDoNotDependOnTheNumberOfThreads) {
  Scenario base = *paper_case(3);
  base.duration_s = 20.0;
  const std::vector<SweepRun> one = run_sweep(base, "nmpc", 5, 6, 1);
  const std::vector<SweepRun> two = run_sweep(base, "nmpc", 5, 6, 2);
  const std::vector<SweepRun> three = run_sweep(base, "pid", 5, 6, 3);
  const std::vector<SweepRun> three_serial = run_sweep(base, "pid", 5, 6, 1);
  ASSERT_EQ(one.size(), 6u);
  ASSERT_EQ(two.size(), 6u);
  for (std::size_t k = 0; k < one.size(); ++k) {
    EXPECT_EQ(one[k].index, static_cast<int>(k));
    EXPECT_EQ(two[k].index, static_cast<int>(k));
    EXPECT_EQ(one[k].all_converged, two[k].all_converged) << k;
    EXPECT_EQ(three[k].all_converged, three_serial[k].all_converged) << k;
    for (int v = 0; v < kPaperCaseVessels; ++v) {
      EXPECT_EQ(one[k].msse_m[v], two[k].msse_m[v]) << "run " << k << " vessel " << v;  // bit for bit
      EXPECT_EQ(three[k].msse_m[v], three_serial[k].msse_m[v]) << "run " << k << " vessel " << v;
    }
  }
}

}  // namespace
}  // namespace usv::sim
