// Sweep runs that brought two vessels closer than d_safe while the separation rows were built
// (docs/separation.md): each must now keep every pair 2.5 m apart. The closest
// approach each reached before the change that fixed it is in the comment.
#include <gtest/gtest.h>

#include <string>

#include "formation_method.hpp"
#include "hal/link_spec.hpp"
#include "separation_metrics.hpp"
#include "simulation.hpp"
#include "sweep.hpp"

namespace usv::sim {
namespace {

struct CloseRun {
  int case_id;
  std::uint64_t seed;
  int index;
  const char* link;  ///< a link spec, or nullptr: offline beacons
  const char* before;
};

void PrintTo(const CloseRun& r, std::ostream* os) {
  *os << "case " << r.case_id << " seed " << r.seed << " run " << r.index << (r.link ? " link " : "") << (r.link ? r.link : "");
}

class FormerlyCloseRun : public ::testing::TestWithParam<CloseRun> {};

TEST_P(FormerlyCloseRun, KeepsEveryPairAtTheSafeDistance) {
  const CloseRun& c = GetParam();
  const Scenario base = *paper_case(c.case_id);
  const Scenario s = apply_variation(base, sweep_variation(base, c.seed, c.index));
  MethodOptions options;
  if (c.link != nullptr) {
    std::string error;
    options.link = hal::parse_link_spec(c.link, error);
    ASSERT_TRUE(options.link.has_value()) << error;
    options.link_spec = c.link;
    options.link_seed = sweep_link_seed(1, c.index);  // what 'sweep --link SPEC' runs
  }
  std::unique_ptr<FormationMethod> method = make_method("nmpc", options);
  const RunResult run = run_simulation(s, *method);
  ASSERT_FALSE(run.diverged);
  ASSERT_TRUE(run.separation.min_m.has_value());
  EXPECT_GE(*run.separation.min_m, safe_distance_m(s))
      << kVesselNames[run.separation.vessel_a] << " and " << kVesselNames[run.separation.vessel_b] << " at "
      << run.separation.at_s << " s (before: " << c.before << ")";
  // Convergence is the sweeps' figure (converged_fraction): run 171 is one of the knots that are
  // still untangling when the run ends (docs/separation.md).
}

INSTANTIATE_TEST_SUITE_P(
    Sweeps, FormerlyCloseRun,
    ::testing::Values(
        // Rows on the LTV positions, normal from the plan everywhere: ran into the leader.
        CloseRun{3, 7, 72, nullptr, "0.23 m"}, CloseRun{3, 7, 2, nullptr, "0.51 m"},
        CloseRun{3, 7, 96, nullptr, "0.65 m"}, CloseRun{3, 7, 171, nullptr, "1.05 m, the followers; later 2.35 m"},
        // Without the planning margin; then with 0.3 m at h = 0.2 s (2.38 and 2.35 m).
        CloseRun{3, 7, 120, nullptr, "2.15 m"},
        // The leader's trigger at d_safe, beacons up to 0.4 s old.
        CloseRun{2, 7, 3, "delay=0.2,loss=0.1", "2.40 m"}));

}  // namespace
}  // namespace usv::sim
