// A follower's end of the fleet link (firmware/fleet) under attack: 102 000 datagrams from
// someone in radio range (forged with a wrong key, the insider's wrong role, bit-flipped,
// truncated, from a stranger, replayed) and the trajectory the follower follows never changes.
#include <gtest/gtest.h>

#include <cstring>

#include "fleet_link_client.hpp"
#include "hal/memory_fleet_link.hpp"
#include "hal/simulated_clock.hpp"
#include "link_attacker.hpp"
#include "separate_buses.hpp"

namespace usv::fleet {
namespace {

ctl::LeaderBroadcast genuine_broadcast() {
  ctl::LeaderBroadcast b;
  b.time_s = 12.3;
  b.stride_steps = 1;
  b.count = 11;
  for (int i = 0; i < b.count; ++i) {
    ctl::BroadcastPoint& p = b.points[static_cast<std::size_t>(i)];
    p.x_m = 10.0 + 0.5 * i;
    p.y_m = -4.0 + 0.25 * i;
    p.vx_mps = 0.5;
    p.vy_mps = 0.25;
    p.heading_rad = 0.46;
  }
  return b;
}

bool same(const ctl::LeaderBroadcast& a, const ctl::LeaderBroadcast& b) {
  if (a.time_s != b.time_s || a.count != b.count || a.stride_steps != b.stride_steps) return false;
  for (int i = 0; i < a.count; ++i) {
    const auto& p = a.points[static_cast<std::size_t>(i)];
    const auto& q = b.points[static_cast<std::size_t>(i)];
    if (p.x_m != q.x_m || p.y_m != q.y_m || p.vx_mps != q.vx_mps || p.vy_mps != q.vy_mps || p.heading_rad != q.heading_rad) {
      return false;
    }
  }
  return true;
}

TEST(FleetLinkClient, AHundredThousandHostileDatagramsNeverChangeTheFollowersReference) {
  hal::SimulatedClock clock;
  auto network = std::make_unique<hal::MemoryLinkNetwork>(clock, 4, 7);  // leader, two followers, the air
  std::array<std::uint8_t, link::kKeyBytes> bytes{};
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(i * 13u + 1u);
  const link::FleetKey key(bytes.data());
  FleetLinkSettings s;
  s.fleet_id = 1;
  s.vessel_count = 3;
  s.own_id = 0;
  const std::int64_t t0 = plant::kGnssEpochNs;
  FleetLinkClient leader(network->endpoint(0), key, s, link::sequence_start_from_gnss(t0));
  s.own_id = 1;
  FleetLinkClient follower(network->endpoint(1), key, s, link::sequence_start_from_gnss(t0));
  sim::LinkAttacker attacker(network->endpoint(3), key, 1, 3);

  const ctl::LeaderBroadcast genuine = genuine_broadcast();
  leader.send_trajectory(genuine, t0);
  follower.receive(t0);
  attacker.listen();
  ASSERT_TRUE(follower.have_trajectory());
  const ctl::LeaderBroadcast held = follower.trajectory();
  ASSERT_EQ(follower.receiver_counters().accepted, 1u);

  ctl::LeaderBroadcast displaced = genuine;
  for (ctl::BroadcastPoint& p : displaced.points) p.y_m += 50.0;
  constexpr int kRounds = 17'000;  // 6 datagrams each
  for (int k = 0; k < kRounds; ++k) {
    const std::int64_t now = t0 + 100'000 * (k + 1);  // 0.1 ms apart: all within the maximum age
    clock.set_ns(now - t0);
    attacker.forge(displaced, now);
    attacker.replay();
    follower.receive(now);
    leader.receive(now);
    ASSERT_TRUE(same(follower.trajectory(), held)) << "round " << k;
  }
  const sim::AttackerCounters& a = attacker.counters();
  EXPECT_EQ(a.forged_sent + a.replayed_sent, 6L * kRounds);
  EXPECT_EQ(a.send_failures, 0);
  const link::ReceiverCounters& r = follower.receiver_counters();
  EXPECT_EQ(r.accepted, 1u);
  EXPECT_EQ(r.total(), 1u + 6u * kRounds);
  EXPECT_EQ(r.bad_mac, 3u * kRounds) << "wrong key, bit flip, stranger's header";
  EXPECT_EQ(r.malformed, 1u * kRounds);
  EXPECT_EQ(r.own_id, 1u * kRounds) << "the insider claims follower 1, the receiver";
  EXPECT_EQ(r.replayed, 1u * kRounds) << "the genuine datagram, again and again";
  EXPECT_EQ(follower.counters().trajectories_taken, 1u);
}

}  // namespace
}  // namespace usv::fleet
