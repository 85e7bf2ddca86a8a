// Offline runs through the fleet link (docs/link.md): the article's cases unchanged with an ideal
// link, and the link-quality curve of case 1 against the figures.
#include <gtest/gtest.h>

#include <cmath>

#include "link_sweep.hpp"
#include "nmpc_method.hpp"
#include "simulation.hpp"

namespace usv::sim {
namespace {

NmpcOptions ours_with_observer() {
  NmpcOptions o;
  o.observer_gains = ctl::observer_gains_scaled(ctl::kOursObserverGainScale);
  return o;
}

class OfflineLinkCase : public ::testing::TestWithParam<int> {};

TEST_P(OfflineLinkCase, AnIdealLinkLeavesTheMsseWithinAMillimetreAndRefusesNothing) {
  const Scenario scenario = *paper_case(GetParam());
  NmpcMethod direct(ours_with_observer());
  const RunResult a = run_simulation(scenario, direct);
  NmpcOptions linked = ours_with_observer();
  linked.link = hal::LinkImpairment{};
  NmpcMethod through(linked);
  const RunResult b = run_simulation(scenario, through);
  for (int i = 0; i < scenario.vessel_count(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    EXPECT_NEAR(b.metrics[k].msse_m, a.metrics[k].msse_m, 1e-3) << kVesselNames[i];
    EXPECT_TRUE(b.metrics[k].converged) << kVesselNames[i];
    const fleet::FleetLinkClient* c = through.link_client(i);
    ASSERT_NE(c, nullptr);
    const link::ReceiverCounters& r = c->receiver_counters();
    EXPECT_EQ(r.total(), r.accepted) << kVesselNames[i] << ": nothing refused on an ideal link";
    if (i > 0) {
      // Every step's trajectory taken, none held back, never degraded or stopped.
      EXPECT_EQ(c->counters().trajectories_taken, static_cast<std::uint64_t>(b.records.size())) << kVesselNames[i];
      EXPECT_EQ(through.stats(i).held_course_steps + through.stats(i).stopped_steps, 0) << kVesselNames[i];
    }
  }
}

INSTANTIATE_TEST_SUITE_P(PaperCases, OfflineLinkCase, ::testing::Values(1, 2, 3));

TEST(LinkSweep, CaseOneConvergesUpToHalfASecondAndThirtyPercentLossAndDegradesGracefully) {
  const std::vector<LinkSweepPoint> points = run_link_sweep(*paper_case(1), 0);
  ASSERT_EQ(points.size(), link_sweep_grid().size());
  const LinkSweepPoint* ideal = nullptr;
  const LinkSweepPoint* typical = nullptr;
  for (const LinkSweepPoint& p : points) {
    if (p.delay_s == 0.0 && p.loss == 0.0) ideal = &p;
    if (p.delay_s == 0.2 && p.loss == 0.1 && !p.burst) typical = &p;
    if (p.delay_s <= 0.5 && p.loss <= 0.3 && !p.burst) {
      EXPECT_TRUE(p.converged) << "delay " << p.delay_s << " loss " << p.loss;
    }
    // Bursts too: with the beacons' growth in the leader's trigger, 50 % in bursts broke case 1 at
    // every delay (the leader yielded to a follower in its slot, docs/link.md).
    if (p.delay_s <= 0.5 && p.burst) {
      EXPECT_TRUE(p.converged) << "delay " << p.delay_s << " loss " << p.loss << " in bursts";
    }
  }
  ASSERT_NE(ideal, nullptr);
  ASSERT_NE(typical, nullptr);
  for (std::size_t j = 0; j < ideal->followers_msse_m.size(); ++j) {
    EXPECT_LE(typical->followers_msse_m[j], 1.5 * ideal->followers_msse_m[j]) << "follower" << j + 1;
  }
}

}  // namespace
}  // namespace usv::sim
