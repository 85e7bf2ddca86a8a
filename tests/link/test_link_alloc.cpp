// No heap in the hot path of the link: building a datagram and every outcome of accept()
// (tests/support allocation counter: operator new and, outside the sanitizers, malloc).
#include <gtest/gtest.h>

#include <array>

#include "alloc_counter.hpp"
#include "link/link_receiver.hpp"
#include "link/link_sender.hpp"
#include "link_test_support.hpp"

namespace usv::link::test {
namespace alloc_tests {

TEST(LinkAlloc, BuildingAndAcceptingDatagramsUseNoHeap) {
  expect_crypto_ready();
  const FleetKey key(test_key_bytes());
  const FleetKey other(other_key_bytes());
  ReceiverConfig config;
  config.own_id = 1;
  config.fleet_id = 7;
  LinkReceiver rx(key, config);
  LinkSender leader(key, {7, 0}, 1);
  LinkSender follower(key, {7, 2}, 1);
  LinkSender self(key, {7, 1}, 1);
  LinkSender forger(other, {7, 0}, 1000);
  const LeaderTrajectory trajectory = sample_trajectory();
  const StateBeacon beacon = sample_beacon();
  std::array<std::uint8_t, kMaxDatagramBytes> d{};
  std::array<std::uint8_t, kMaxDatagramBytes> copy{};
  std::size_t n = 0;
  Received out;
  std::array<std::uint64_t, kReceiveStatusCount> seen{};

  usv::test::AllocationCounter counter;
  for (int i = 0; i < 200; ++i) {
    const std::int64_t now = kNowNs + i * 100 * kMsNs;
    ASSERT_EQ(leader.build(trajectory, now, d.data(), d.size(), n), EncodeStatus::kOk);
    ++seen[static_cast<std::size_t>(rx.accept(d.data(), n, now, out))];                  // accepted
    ++seen[static_cast<std::size_t>(rx.accept(d.data(), n, now, out))];                  // replayed
    ++seen[static_cast<std::size_t>(rx.accept(d.data(), n - 1, now, out))];              // malformed
    copy = d;
    copy[40] ^= 1;
    ++seen[static_cast<std::size_t>(rx.accept(copy.data(), n, now, out))];               // bad MAC
    ASSERT_EQ(follower.build(beacon, now, d.data(), d.size(), n), EncodeStatus::kOk);
    ++seen[static_cast<std::size_t>(rx.accept(d.data(), n, now + 2000 * kMsNs, out))];   // too old
    ASSERT_EQ(follower.build(beacon, now + 2000 * kMsNs, d.data(), d.size(), n), EncodeStatus::kOk);
    ++seen[static_cast<std::size_t>(rx.accept(d.data(), n, now, out))];                  // from the future
    ASSERT_EQ(follower.build(trajectory, now, d.data(), d.size(), n), EncodeStatus::kOk);
    ++seen[static_cast<std::size_t>(rx.accept(d.data(), n, now, out))];                  // wrong role
    ASSERT_EQ(self.build(beacon, now, d.data(), d.size(), n), EncodeStatus::kOk);
    ++seen[static_cast<std::size_t>(rx.accept(d.data(), n, now, out))];                  // own id
    ASSERT_EQ(forger.build(beacon, now, d.data(), d.size(), n), EncodeStatus::kOk);
    ++seen[static_cast<std::size_t>(rx.accept(d.data(), n, now, out))];                  // bad MAC
  }
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_EQ(counter.deallocations(), 0u);
  EXPECT_EQ(seen[static_cast<std::size_t>(ReceiveStatus::kAccepted)], 200u);
  for (ReceiveStatus s : {ReceiveStatus::kReplayed, ReceiveStatus::kMalformed, ReceiveStatus::kTooOld,
                          ReceiveStatus::kFromTheFuture, ReceiveStatus::kWrongRole, ReceiveStatus::kOwnId}) {
    EXPECT_EQ(seen[static_cast<std::size_t>(s)], 200u) << to_string(s);
  }
  EXPECT_EQ(seen[static_cast<std::size_t>(ReceiveStatus::kBadMac)], 400u);
}

// The counter sees a heap allocation here, so the zero above is a measurement.
TEST(LinkAlloc, TheCounterSeesAnAllocation) {
  usv::test::AllocationCounter counter;
  auto* p = new int(5);
  EXPECT_EQ(*p, 5);
  delete p;
  EXPECT_GE(counter.allocations(), 1u);
}

}  // namespace alloc_tests
}  // namespace usv::link::test
