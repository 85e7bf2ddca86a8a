// The separation rows' view of the fleet (firmware/fleet/neighbour_set.hpp): each beacon becomes a
// neighbour with the age its GNSS send time gives, in increasing id, this vessel left out; a
// failsafe vessel has no plan and a vessel that is not tracking does not yield.
#include <gtest/gtest.h>

#include <cmath>

#include "fleet_link_client.hpp"
#include "neighbour_set.hpp"

namespace usv::fleet {
namespace {

constexpr std::int64_t kNowNs = 1'700'000'000'000'000'000;

link::StateBeacon beacon_at(double x_m, double y_m, int points) {
  link::StateBeacon b;
  b.x_m = x_m;
  b.y_m = y_m;
  b.vx_mps = 0.5;
  b.vy_mps = -0.25;
  b.stride_s = 0.1;
  b.count = points;
  for (int p = 0; p < points; ++p) b.points[static_cast<std::size_t>(p)] = {x_m + 0.05 * (p + 1), y_m - 0.025 * (p + 1)};
  return b;
}

TEST(NeighbourSet, EveryOtherVesselHeardFromInIdOrderWithItsAge) {
  std::array<NeighbourBeacon, link::kMaxVessels> beacons{};
  beacons[0] = {true, kNowNs - 100'000'000, beacon_at(10.0, 0.0, 21)};  // the leader, 0.1 s ago
  beacons[1] = {true, kNowNs - 50'000'000, beacon_at(5.0, 5.0, 21)};    // this vessel: left out
  beacons[3] = {true, kNowNs - 2'500'000'000, beacon_at(-3.0, 7.0, 8)}; // 2.5 s ago
  // beacons[2]: never heard from; beacons[4]: beyond the fleet of four.
  beacons[4] = {true, kNowNs, beacon_at(0.0, 0.0, 3)};
  mpc::NeighbourSet set;
  neighbours_from_beacons(beacons, 4, 1, 0, kNowNs, set);
  ASSERT_EQ(set.count, 2);
  const mpc::NeighbourPrediction& leader = set.items[0];
  EXPECT_EQ(leader.id, 0);
  EXPECT_EQ(leader.role, mpc::VesselRole::kLeader);
  EXPECT_DOUBLE_EQ(leader.age_s, 0.1);
  EXPECT_EQ(leader.position_m, Eigen::Vector2d(10.0, 0.0));
  EXPECT_EQ(leader.velocity_mps, Eigen::Vector2d(0.5, -0.25));
  EXPECT_DOUBLE_EQ(leader.stride_s, 0.1);
  ASSERT_EQ(leader.count, 21);
  EXPECT_EQ(leader.points[20], Eigen::Vector2d(10.0 + 0.05 * 21, -0.025 * 21));
  const mpc::NeighbourPrediction& other = set.items[1];
  EXPECT_EQ(other.id, 3);
  EXPECT_EQ(other.role, mpc::VesselRole::kFollower);
  EXPECT_DOUBLE_EQ(other.age_s, 2.5);  // stale: its region grows, it stays
  EXPECT_EQ(other.count, 8);
}

TEST(NeighbourSet, AFailsafeVesselHasNoPlanAndNoVesselNotTrackingYields) {
  std::array<NeighbourBeacon, link::kMaxVessels> beacons{};
  beacons[1] = {true, kNowNs, beacon_at(1.0, 2.0, 21)};
  beacons[1].beacon.mode = link::VesselMode::kFailsafe;
  beacons[2] = {true, kNowNs, beacon_at(3.0, 4.0, 21)};
  beacons[2].beacon.mode = link::VesselMode::kDegraded;
  mpc::NeighbourSet set;
  neighbours_from_beacons(beacons, 3, 0, 0, kNowNs, set);
  ASSERT_EQ(set.count, 2);
  EXPECT_EQ(set.items[0].count, 0);  // drifting: its position and velocity only
  EXPECT_EQ(set.items[0].role, mpc::VesselRole::kLeader);
  EXPECT_EQ(set.items[1].count, 21);
  EXPECT_EQ(set.items[1].role, mpc::VesselRole::kLeader);
}

TEST(NeighbourSet, ABeaconFromTheFutureIsAgeZeroAndACorruptCountIsBounded) {
  std::array<NeighbourBeacon, link::kMaxVessels> beacons{};
  beacons[2] = {true, kNowNs + 200'000'000, beacon_at(1.0, 1.0, 21)};
  beacons[2].beacon.count = 1000;
  mpc::NeighbourSet set;
  neighbours_from_beacons(beacons, 3, 0, 0, kNowNs, set);
  ASSERT_EQ(set.count, 1);
  EXPECT_EQ(set.items[0].age_s, 0.0);
  EXPECT_EQ(set.items[0].count, mpc::kNeighbourMaxPoints);
}

TEST(NeighbourSet, AFullFleetGivesEightNeighbours) {
  std::array<NeighbourBeacon, link::kMaxVessels> beacons{};
  for (int i = 0; i < link::kMaxVessels; ++i) beacons[static_cast<std::size_t>(i)] = {true, kNowNs, beacon_at(i, 0.0, 1)};
  mpc::NeighbourSet set;
  neighbours_from_beacons(beacons, link::kMaxVessels, 4, 0, kNowNs, set);
  ASSERT_EQ(set.count, mpc::kMaxNeighbours);
  for (int j = 0; j < set.count; ++j) EXPECT_EQ(set.items[static_cast<std::size_t>(j)].id, j < 4 ? j : j + 1);
}

// What a run without a link hands its neighbours: each field as the receiver decodes it, within
// half its step (positions and velocities in mm and mm/s), points included; a beacon the codec
// refuses comes back unchanged rather than silently altered.
TEST(AsCarried, QuantizesEveryFieldAsTheLinkDoes) {
  link::StateBeacon b = beacon_at(12.34567891, -7.65432109, 5);
  b.heading_rad = 1.2345678;
  const link::StateBeacon c = as_carried(b);
  EXPECT_EQ(c.count, b.count);
  EXPECT_EQ(c.mode, b.mode);
  EXPECT_NEAR(c.x_m, b.x_m, 0.5e-3);
  EXPECT_NEAR(c.y_m, b.y_m, 0.5e-3);
  EXPECT_NE(c.x_m, b.x_m) << "not quantized: the test value is on the grid";
  EXPECT_DOUBLE_EQ(c.x_m * 1e3, std::round(c.x_m * 1e3));
  EXPECT_NEAR(c.vx_mps, b.vx_mps, 0.5e-3);
  EXPECT_NEAR(c.heading_rad, b.heading_rad, 1e-3);
  for (int p = 0; p < b.count; ++p) {
    const auto k = static_cast<std::size_t>(p);
    EXPECT_NEAR(c.points[k].x_m, b.points[k].x_m, 0.5e-3) << p;
    EXPECT_NEAR(c.points[k].y_m, b.points[k].y_m, 0.5e-3) << p;
  }
  EXPECT_EQ(as_carried(c).x_m, c.x_m) << "a carried beacon is carried unchanged";
  link::StateBeacon bad = b;
  bad.x_m = std::nan("");
  EXPECT_TRUE(std::isnan(as_carried(bad).x_m));
  EXPECT_EQ(as_carried(bad).y_m, b.y_m);
}

}  // namespace
}  // namespace usv::fleet
