// MemoryCanNetwork without faults: who receives, in which order, with which time stamp, and
// what happens when a queue is full or an endpoint is down.
#include <gtest/gtest.h>

#include <memory>

#include "can_test_support.hpp"
#include "hal/memory_can_network.hpp"
#include "hal/sim_pgn.hpp"
#include "hal/simulated_clock.hpp"

namespace usv::hal {
namespace {

using test::kHeadingId;
using test::number_of;
using test::numbered_frame;

class NetworkTest : public ::testing::Test {
 protected:
  SimulatedClock clock{1'000};
  std::unique_ptr<MemoryCanNetwork> network = std::make_unique<MemoryCanNetwork>(clock, 3);
};

TEST(SimPgn, MatchesTheNmea2000Layout) {
  EXPECT_EQ(sim::pgn_of(kHeadingId), test::kHeadingPgn);
  EXPECT_EQ(sim::pgn_of(test::kPositionId), test::kPositionPgn);
  // PDU1 (PF < 240): the PS byte is a destination address, not part of the PGN.
  const std::uint32_t iso_request_to_0x23 = (6U << 26) | (0xEAU << 16) | (0x23U << 8) | 0x10U;
  EXPECT_EQ(sim::pgn_of(iso_request_to_0x23), 59904U);
}

TEST_F(NetworkTest, DeliversToEveryOtherEndpointOnly) {
  ASSERT_EQ(network->send_from(0, numbered_frame(kHeadingId, 7)), CanStatus::kOk);
  ReceivedFrame received;
  EXPECT_EQ(network->endpoint(0).receive(received), CanStatus::kEmpty);
  for (std::size_t i = 1; i < 3; ++i) {
    ASSERT_EQ(network->endpoint(i).receive(received), CanStatus::kOk);
    EXPECT_EQ(received.frame, numbered_frame(kHeadingId, 7));
    EXPECT_EQ(received.receive_time_ns, 1'000);
    EXPECT_EQ(network->endpoint(i).receive(received), CanStatus::kEmpty);
  }
  EXPECT_EQ(network->counters(0).sent, 1U);
  EXPECT_EQ(network->totals().delivered, 2U);
}

TEST_F(NetworkTest, ReceiveOwnDeliversBackToTheSender) {
  ASSERT_TRUE(network->set_receive_own(0, true));
  network->endpoint(0).send(numbered_frame(kHeadingId, 1));
  ReceivedFrame received;
  ASSERT_EQ(network->endpoint(0).receive(received), CanStatus::kOk);
  EXPECT_EQ(number_of(received.frame), 1U);
}

TEST_F(NetworkTest, KeepsSendOrderAcrossSenders) {
  for (std::uint32_t n = 0; n < 100; ++n) {
    clock.advance_ns(10);
    ASSERT_EQ(network->endpoint(n % 2).send(numbered_frame(kHeadingId, n)), CanStatus::kOk);
  }
  // Endpoint 2 hears both senders, interleaved as sent, stamped at send time.
  ReceivedFrame received;
  for (std::uint32_t n = 0; n < 100; ++n) {
    ASSERT_EQ(network->endpoint(2).receive(received), CanStatus::kOk);
    EXPECT_EQ(number_of(received.frame), n);
    EXPECT_EQ(received.receive_time_ns, 1'000 + 10 * static_cast<std::int64_t>(n + 1));
  }
  EXPECT_EQ(network->endpoint(2).receive(received), CanStatus::kEmpty);
}

TEST_F(NetworkTest, FullQueueDropsAndCountsWithoutBlocking) {
  const std::uint32_t extra = 10;
  const std::uint32_t total = MemoryCanNetwork::kQueueFrames + extra;
  for (std::uint32_t n = 0; n < total; ++n) {
    ASSERT_EQ(network->endpoint(0).send(numbered_frame(kHeadingId, n)), CanStatus::kOk);
  }
  EXPECT_EQ(network->queued(1), MemoryCanNetwork::kQueueFrames);
  EXPECT_EQ(network->counters(1).overflowed, extra);
  EXPECT_EQ(network->counters(2).overflowed, extra);
  EXPECT_EQ(network->counters(1).delivered, MemoryCanNetwork::kQueueFrames);
  // The oldest frames are kept; the newest were refused.
  ReceivedFrame received;
  for (std::uint32_t n = 0; n < MemoryCanNetwork::kQueueFrames; ++n) {
    ASSERT_EQ(network->endpoint(1).receive(received), CanStatus::kOk);
    EXPECT_EQ(number_of(received.frame), n);
  }
  EXPECT_EQ(network->endpoint(1).receive(received), CanStatus::kEmpty);
}

TEST_F(NetworkTest, DownEndpointAnswersDownAndMissesTraffic) {
  ASSERT_TRUE(network->set_down(1, true));
  EXPECT_TRUE(network->is_down(1));
  ReceivedFrame received;
  EXPECT_EQ(network->endpoint(1).send(numbered_frame(kHeadingId, 0)), CanStatus::kDown);
  EXPECT_EQ(network->endpoint(1).receive(received), CanStatus::kDown);
  EXPECT_EQ(network->endpoint(0).send(numbered_frame(kHeadingId, 1)), CanStatus::kOk);
  EXPECT_EQ(network->counters(1).down_discarded, 1U);
  ASSERT_EQ(network->endpoint(2).receive(received), CanStatus::kOk);  // others unaffected
  EXPECT_EQ(number_of(received.frame), 1U);

  ASSERT_TRUE(network->set_down(1, false));
  EXPECT_EQ(network->endpoint(1).receive(received), CanStatus::kEmpty);  // missed while down
  network->endpoint(0).send(numbered_frame(kHeadingId, 2));
  ASSERT_EQ(network->endpoint(1).receive(received), CanStatus::kOk);
  EXPECT_EQ(number_of(received.frame), 2U);
  EXPECT_EQ(network->counters(1).sent, 0U);
}

TEST_F(NetworkTest, InvalidFramesAndIndicesAreStatusValues) {
  CanFrame too_long = numbered_frame(kHeadingId, 0);
  too_long.length = 9;
  EXPECT_EQ(network->endpoint(0).send(too_long), CanStatus::kError);
  CanFrame wide_id = numbered_frame(0x20000000U, 0);
  EXPECT_EQ(network->endpoint(0).send(wide_id), CanStatus::kError);
  EXPECT_EQ(network->counters(0).sent, 0U);

  // Endpoint 3 exists in storage but not on this 3-endpoint network.
  ReceivedFrame received;
  EXPECT_EQ(network->endpoint(3).send(numbered_frame(kHeadingId, 0)), CanStatus::kDown);
  EXPECT_EQ(network->endpoint(3).receive(received), CanStatus::kDown);
  EXPECT_EQ(network->send_from(3, numbered_frame(kHeadingId, 0)), CanStatus::kError);
  EXPECT_FALSE(network->set_down(3, true));
  EXPECT_EQ(network->counters(3).sent, 0U);
  EXPECT_EQ(network->queued(3), 0U);
}

TEST(MemoryCanNetwork, ClampsTheEndpointCount) {
  SimulatedClock clock;
  auto none = std::make_unique<MemoryCanNetwork>(clock, 0);
  EXPECT_EQ(none->endpoint_count(), 1U);
  auto many = std::make_unique<MemoryCanNetwork>(clock, 99);
  EXPECT_EQ(many->endpoint_count(), MemoryCanNetwork::kMaxEndpoints);
}

TEST(MemoryCanNetwork, ZeroLengthFramesTravel) {
  SimulatedClock clock;
  auto network = std::make_unique<MemoryCanNetwork>(clock, 2);
  CanFrame empty;
  empty.id = kHeadingId;
  ASSERT_EQ(network->endpoint(0).send(empty), CanStatus::kOk);
  ReceivedFrame received;
  ASSERT_EQ(network->endpoint(1).receive(received), CanStatus::kOk);
  EXPECT_EQ(received.frame.length, 0U);
}

}  // namespace
}  // namespace usv::hal
