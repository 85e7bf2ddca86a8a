// Fault injection on the MemoryCanNetwork, each kind with a fixed seed, and the filters that
// choose which deliveries a rule touches.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "can_test_support.hpp"
#include "hal/memory_can_network.hpp"
#include "hal/simulated_clock.hpp"

namespace usv::hal {
namespace {

using test::kHeadingId;
using test::kPositionId;
using test::number_of;
using test::numbered_frame;

constexpr std::uint64_t kSeed = 20250901;
constexpr std::uint32_t kFrames = 10'000;

class FaultTest : public ::testing::Test {
 protected:
  // Endpoint 0 sends; endpoints 1 and 2 listen.
  SimulatedClock clock{0};
  std::unique_ptr<MemoryCanNetwork> network = std::make_unique<MemoryCanNetwork>(clock, 3, kSeed);

  int add(const FaultSettings& settings, const FaultFilter& filter = {}) {
    FaultRule rule;
    rule.settings = settings;
    rule.filter = filter;
    return network->add_fault_rule(rule);
  }

  std::vector<ReceivedFrame> drain(std::size_t endpoint) {
    std::vector<ReceivedFrame> frames;
    ReceivedFrame received;
    while (network->endpoint(endpoint).receive(received) == CanStatus::kOk) {
      frames.push_back(received);
    }
    return frames;
  }

  // Sends `count` numbered frames 1 ms apart, draining endpoint 1 after each; returns what
  // endpoint 1 received.
  std::vector<ReceivedFrame> send_and_collect(std::uint32_t count, std::uint32_t id = kHeadingId) {
    std::vector<ReceivedFrame> all;
    for (std::uint32_t n = 0; n < count; ++n) {
      clock.advance_ns(1'000'000);
      EXPECT_EQ(network->endpoint(0).send(numbered_frame(id, n)), CanStatus::kOk);
      for (const ReceivedFrame& r : drain(1)) all.push_back(r);
      drain(2);
    }
    return all;
  }
};

TEST_F(FaultTest, InvalidRulesAreRefused) {
  FaultSettings bad;
  bad.drop_probability = 1.5;
  EXPECT_EQ(add(bad), -1);
  bad.drop_probability = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(add(bad), -1);
  FaultSettings negative_delay;
  negative_delay.delay_ns = -1;
  EXPECT_EQ(add(negative_delay), -1);
  FaultFilter empty_window;
  empty_window.start_ns = 10;
  empty_window.end_ns = 10;
  EXPECT_EQ(add({}, empty_window), -1);
}

TEST_F(FaultTest, RuleTableHasAFixedCapacity) {
  for (std::size_t i = 0; i < MemoryCanNetwork::kMaxFaultRules; ++i) {
    EXPECT_EQ(add({}), static_cast<int>(i));
  }
  EXPECT_EQ(add({}), -1);
  EXPECT_TRUE(network->remove_fault_rule(3));
  EXPECT_FALSE(network->remove_fault_rule(3));
  EXPECT_FALSE(network->remove_fault_rule(-1));
  EXPECT_FALSE(network->remove_fault_rule(99));
  EXPECT_EQ(add({}), 3);
  network->clear_fault_rules();
  EXPECT_EQ(add({}), 0);
}

TEST_F(FaultTest, DropMatchesTheProbability) {
  FaultSettings drop;
  drop.drop_probability = 0.3;
  ASSERT_GE(add(drop), 0);
  const std::vector<ReceivedFrame> received = send_and_collect(kFrames);
  const double fraction = 1.0 - static_cast<double>(received.size()) / kFrames;
  // 4 standard deviations of a binomial(10000, 0.3) fraction is 0.018.
  EXPECT_NEAR(fraction, 0.3, 0.02);
  EXPECT_EQ(network->counters(1).dropped + received.size(), kFrames);
  // Survivors keep their order.
  for (std::size_t i = 1; i < received.size(); ++i) {
    EXPECT_LT(number_of(received[i - 1].frame), number_of(received[i].frame));
  }
}

TEST_F(FaultTest, SameSeedSameFaults) {
  FaultSettings drop;
  drop.drop_probability = 0.5;
  ASSERT_GE(add(drop), 0);
  const std::vector<ReceivedFrame> first = send_and_collect(500);
  SimulatedClock other_clock;
  auto other = std::make_unique<MemoryCanNetwork>(other_clock, 3, kSeed);
  FaultRule rule;
  rule.settings = drop;
  ASSERT_GE(other->add_fault_rule(rule), 0);
  std::vector<std::uint32_t> second;
  for (std::uint32_t n = 0; n < 500; ++n) {
    other->endpoint(0).send(numbered_frame(kHeadingId, n));
    ReceivedFrame r;
    while (other->endpoint(1).receive(r) == CanStatus::kOk) second.push_back(number_of(r.frame));
    while (other->endpoint(2).receive(r) == CanStatus::kOk) {
    }
  }
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t i = 0; i < first.size(); ++i) EXPECT_EQ(number_of(first[i].frame), second[i]);
}

TEST_F(FaultTest, DuplicatesArriveTwiceInARow) {
  FaultSettings duplicate;
  duplicate.duplicate_probability = 0.25;
  ASSERT_GE(add(duplicate), 0);
  const std::vector<ReceivedFrame> received = send_and_collect(kFrames);
  const std::uint64_t duplicated = network->counters(1).duplicated;
  EXPECT_EQ(received.size(), kFrames + duplicated);
  EXPECT_NEAR(static_cast<double>(duplicated) / kFrames, 0.25, 0.02);
  // Every frame appears once or twice, the copies adjacent and identical.
  std::uint32_t expected = 0;
  std::uint64_t pairs = 0;
  for (std::size_t i = 0; i < received.size(); ++i) {
    ASSERT_EQ(number_of(received[i].frame), expected);
    if (i + 1 < received.size() && number_of(received[i + 1].frame) == expected) {
      EXPECT_EQ(received[i].frame, received[i + 1].frame);
      EXPECT_EQ(received[i].receive_time_ns, received[i + 1].receive_time_ns);
      ++i;
      ++pairs;
    }
    ++expected;
  }
  EXPECT_EQ(expected, kFrames);
  EXPECT_EQ(pairs, duplicated);
}

TEST_F(FaultTest, CorruptionFlipsExactlyOneDataBit) {
  FaultSettings corrupt;
  corrupt.corrupt_probability = 1.0;
  ASSERT_GE(add(corrupt), 0);
  const std::vector<ReceivedFrame> received = send_and_collect(2000, kPositionId);
  ASSERT_EQ(received.size(), 2000U);
  std::vector<int> bytes_hit(8, 0);
  for (std::size_t n = 0; n < received.size(); ++n) {
    const CanFrame sent = numbered_frame(kPositionId, static_cast<std::uint32_t>(n));
    const CanFrame& got = received[n].frame;
    EXPECT_EQ(got.id, sent.id);
    EXPECT_EQ(got.length, sent.length);
    int flipped_bits = 0;
    for (std::size_t b = 0; b < 8; ++b) {
      const int bits = std::popcount(static_cast<unsigned>(got.data[b] ^ sent.data[b]));
      flipped_bits += bits;
      if (bits > 0) ++bytes_hit[b];
    }
    EXPECT_EQ(flipped_bits, 1) << "frame " << n;
  }
  for (int hits : bytes_hit) EXPECT_GT(hits, 100);  // every byte position gets hit
  EXPECT_EQ(network->counters(1).corrupted, 2000U);
}

TEST_F(FaultTest, ReorderSwapsWithTheNextFrame) {
  FaultSettings reorder;
  reorder.reorder_probability = 1.0;
  ASSERT_GE(add(reorder), 0);
  const std::vector<ReceivedFrame> received = send_and_collect(10);
  // Each frame is held until the next one, which goes first: 1 0 3 2 5 4 ...
  ASSERT_EQ(received.size(), 10U);
  const std::uint32_t expected[] = {1, 0, 3, 2, 5, 4, 7, 6, 9, 8};
  for (std::size_t i = 0; i < 10; ++i) EXPECT_EQ(number_of(received[i].frame), expected[i]);
  EXPECT_EQ(network->counters(1).reordered, 5U);
  // Receive time stamps stay non-decreasing in queue order.
  for (std::size_t i = 1; i < received.size(); ++i) {
    EXPECT_LE(received[i - 1].receive_time_ns, received[i].receive_time_ns);
  }
}

TEST_F(FaultTest, PartialReorderKeepsEveryFrame) {
  FaultSettings reorder;
  reorder.reorder_probability = 0.1;
  ASSERT_GE(add(reorder), 0);
  std::vector<ReceivedFrame> received = send_and_collect(kFrames);
  std::uint64_t swaps = 0;
  for (std::size_t i = 1; i < received.size(); ++i) {
    if (number_of(received[i].frame) < number_of(received[i - 1].frame)) ++swaps;
  }
  EXPECT_EQ(swaps, network->counters(1).reordered);
  EXPECT_GT(swaps, 500U);
  // At most the last frame may still be held back.
  EXPECT_GE(received.size(), kFrames - 1);
}

TEST_F(FaultTest, DelayHoldsFramesUntilDue) {
  FaultSettings delay;
  delay.delay_ns = 5'000'000;
  ASSERT_GE(add(delay), 0);
  clock.set_ns(1'000'000'000);
  ASSERT_EQ(network->endpoint(0).send(numbered_frame(kHeadingId, 0)), CanStatus::kOk);
  clock.advance_ns(1'000'000);
  ASSERT_EQ(network->endpoint(0).send(numbered_frame(kHeadingId, 1)), CanStatus::kOk);
  EXPECT_EQ(network->pending(), 4U);  // two frames to two listeners
  ReceivedFrame received;
  clock.set_ns(1'004'999'999);
  EXPECT_EQ(network->endpoint(1).receive(received), CanStatus::kEmpty);
  clock.set_ns(1'005'000'000);
  ASSERT_EQ(network->endpoint(1).receive(received), CanStatus::kOk);
  EXPECT_EQ(number_of(received.frame), 0U);
  EXPECT_EQ(received.receive_time_ns, 1'005'000'000);  // stamped when it arrives
  EXPECT_EQ(network->endpoint(1).receive(received), CanStatus::kEmpty);
  clock.set_ns(1'010'000'000);
  ASSERT_EQ(network->endpoint(1).receive(received), CanStatus::kOk);
  EXPECT_EQ(number_of(received.frame), 1U);
  EXPECT_EQ(received.receive_time_ns, 1'006'000'000);
  EXPECT_EQ(network->counters(1).delayed, 2U);
}

TEST_F(FaultTest, DelayedFramesArriveBeforeLaterSends) {
  FaultFilter only_heading;
  only_heading.pgn = test::kHeadingPgn;
  FaultSettings delay;
  delay.delay_ns = 2'000'000;
  ASSERT_GE(add(delay, only_heading), 0);
  ASSERT_EQ(network->endpoint(0).send(numbered_frame(kHeadingId, 0)), CanStatus::kOk);  // due 2 ms
  clock.set_ns(3'000'000);
  ASSERT_EQ(network->endpoint(0).send(numbered_frame(kPositionId, 1)), CanStatus::kOk);
  const std::vector<ReceivedFrame> received = drain(1);
  ASSERT_EQ(received.size(), 2U);
  EXPECT_EQ(number_of(received[0].frame), 0U);
  EXPECT_EQ(received[0].receive_time_ns, 2'000'000);
  EXPECT_EQ(number_of(received[1].frame), 1U);
}

TEST_F(FaultTest, FullPendingBufferCountsOverflow) {
  FaultSettings delay;
  delay.delay_ns = 1'000'000'000;
  FaultFilter to_one;
  to_one.destination_mask = 1U << 1;
  ASSERT_GE(add(delay, to_one), 0);
  const std::uint32_t extra = 5;
  for (std::uint32_t n = 0; n < MemoryCanNetwork::kPendingFrames + extra; ++n) {
    network->endpoint(0).send(numbered_frame(kHeadingId, n));
  }
  EXPECT_EQ(network->pending(), MemoryCanNetwork::kPendingFrames);
  EXPECT_EQ(network->counters(1).overflowed, extra);
  clock.advance_ns(1'000'000'000);
  EXPECT_EQ(drain(1).size(), MemoryCanNetwork::kPendingFrames);
  EXPECT_EQ(network->pending(), 0U);
}

TEST_F(FaultTest, PgnFilterTouchesOnlyThatPgn) {
  FaultFilter heading;
  heading.pgn = test::kHeadingPgn;
  FaultSettings drop;
  drop.drop_probability = 1.0;
  ASSERT_GE(add(drop, heading), 0);
  for (std::uint32_t n = 0; n < 100; ++n) {
    network->endpoint(0).send(numbered_frame(n % 2 == 0 ? kHeadingId : kPositionId, n));
  }
  const std::vector<ReceivedFrame> received = drain(1);
  ASSERT_EQ(received.size(), 50U);
  for (const ReceivedFrame& r : received) EXPECT_EQ(r.frame.id, kPositionId);
}

TEST_F(FaultTest, IdMaskFilterSelectsASourceAddress) {
  FaultFilter from_0x20;
  from_0x20.id_mask = 0xFFU;
  from_0x20.id_value = 0x20U;
  FaultSettings drop;
  drop.drop_probability = 1.0;
  ASSERT_GE(add(drop, from_0x20), 0);
  network->endpoint(0).send(numbered_frame(test::n2k_id(2, test::kHeadingPgn, 0x20), 0));
  network->endpoint(0).send(numbered_frame(test::n2k_id(2, test::kHeadingPgn, 0x21), 1));
  const std::vector<ReceivedFrame> received = drain(1);
  ASSERT_EQ(received.size(), 1U);
  EXPECT_EQ(number_of(received[0].frame), 1U);
}

TEST_F(FaultTest, TimeWindowIsHalfOpen) {
  FaultFilter window;
  window.start_ns = 10'000'000;
  window.end_ns = 20'000'000;
  FaultSettings drop;
  drop.drop_probability = 1.0;
  ASSERT_GE(add(drop, window), 0);
  // Frames at 1, 2, ..., 30 ms: 10..19 ms are lost.
  const std::vector<ReceivedFrame> received = send_and_collect(30);
  ASSERT_EQ(received.size(), 20U);
  for (const ReceivedFrame& r : received) {
    const bool inside = r.receive_time_ns >= 10'000'000 && r.receive_time_ns < 20'000'000;
    EXPECT_FALSE(inside) << r.receive_time_ns;
  }
}

TEST_F(FaultTest, DestinationMaskSelectsTheLink) {
  FaultFilter to_two;
  to_two.destination_mask = 1U << 2;
  FaultSettings drop;
  drop.drop_probability = 1.0;
  ASSERT_GE(add(drop, to_two), 0);
  for (std::uint32_t n = 0; n < 10; ++n) network->endpoint(0).send(numbered_frame(kHeadingId, n));
  EXPECT_EQ(drain(1).size(), 10U);
  EXPECT_EQ(drain(2).size(), 0U);
  EXPECT_EQ(network->counters(2).dropped, 10U);
}

struct PredicateContext {
  int calls = 0;
};

bool odd_numbers(const CanFrame& frame, void* context) {
  ++static_cast<PredicateContext*>(context)->calls;
  return (number_of(frame) & 1U) != 0;
}

TEST_F(FaultTest, PredicateWithContext) {
  PredicateContext context;
  FaultFilter odd;
  odd.predicate = &odd_numbers;
  odd.predicate_context = &context;
  odd.destination_mask = 1U << 1;
  FaultSettings drop;
  drop.drop_probability = 1.0;
  ASSERT_GE(add(drop, odd), 0);
  for (std::uint32_t n = 0; n < 10; ++n) network->endpoint(0).send(numbered_frame(kHeadingId, n));
  const std::vector<ReceivedFrame> received = drain(1);
  ASSERT_EQ(received.size(), 5U);
  for (const ReceivedFrame& r : received) EXPECT_EQ(number_of(r.frame) % 2, 0U);
  EXPECT_EQ(context.calls, 10);  // only for deliveries to endpoint 1
}

TEST_F(FaultTest, RulesCombine) {
  FaultFilter heading;
  heading.pgn = test::kHeadingPgn;
  FaultSettings duplicate;
  duplicate.duplicate_probability = 1.0;
  FaultSettings corrupt;
  corrupt.corrupt_probability = 1.0;
  ASSERT_GE(add(duplicate, heading), 0);
  ASSERT_GE(add(corrupt), 0);
  network->endpoint(0).send(numbered_frame(kHeadingId, 0));
  network->endpoint(0).send(numbered_frame(kPositionId, 1));
  const std::vector<ReceivedFrame> received = drain(1);
  ASSERT_EQ(received.size(), 3U);  // heading twice, position once, all corrupted
  EXPECT_EQ(received[0].frame, received[1].frame);
  EXPECT_FALSE(received[0].frame == numbered_frame(kHeadingId, 0));
  EXPECT_FALSE(received[2].frame == numbered_frame(kPositionId, 1));
  EXPECT_EQ(network->counters(1).corrupted, 2U);
  EXPECT_EQ(network->counters(1).duplicated, 1U);
}

}  // namespace
}  // namespace usv::hal
