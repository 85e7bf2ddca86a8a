// MemoryLinkNetwork: who receives what and when, each impairment with a fixed seed against its
// configured statistics, per-pair settings, the fixed capacities, and determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "hal/link_impairment.hpp"
#include "hal/memory_fleet_link.hpp"
#include "hal/simulated_clock.hpp"
#include "link_test_support.hpp"

namespace usv::hal::memory_fleet_link_test {
namespace {

using test::number_of;
using test::numbered_datagram;
using test::send_numbered;

constexpr std::uint64_t kSeed = 20250918;
constexpr std::int64_t kMs = 1'000'000;

class LinkTest : public ::testing::Test {
 protected:
  SimulatedClock clock{0};
  std::unique_ptr<MemoryLinkNetwork> network = std::make_unique<MemoryLinkNetwork>(clock, 3, kSeed);

  std::vector<ReceivedDatagram> drain(std::size_t endpoint) {
    std::vector<ReceivedDatagram> out;
    ReceivedDatagram d;
    while (network->endpoint(endpoint).receive(d) == LinkStatus::kOk) out.push_back(d);
    return out;
  }

  // Endpoint 0 sends `count` numbered datagrams, one every `spacing_ns` (the first at
  // clock + spacing); endpoint 1's arrivals are collected after each send, endpoint 2 drained.
  // Afterwards the clock runs on by `tail_ns` to collect what is still in flight.
  std::vector<ReceivedDatagram> send_and_collect(std::uint32_t count, std::int64_t spacing_ns = kMs,
                                                 std::int64_t tail_ns = 0, std::size_t length = 16) {
    std::vector<ReceivedDatagram> all;
    for (std::uint32_t n = 0; n < count; ++n) {
      clock.advance_ns(spacing_ns);
      EXPECT_EQ(send_numbered(network->endpoint(0), n, length), LinkStatus::kOk);
      for (const ReceivedDatagram& r : drain(1)) all.push_back(r);
      drain(2);
    }
    clock.advance_ns(tail_ns);
    for (const ReceivedDatagram& r : drain(1)) all.push_back(r);
    drain(2);
    return all;
  }
};

// Standard deviation of the share of successes of n Bernoulli(p) trials.
double binomial_sigma(double p, double n) { return std::sqrt(p * (1.0 - p) / n); }

TEST(LinkStatusNames, EveryStatusHasItsWordAndOthersAreUnknown) {
  EXPECT_STREQ(to_string(LinkStatus::kOk), "ok");
  EXPECT_STREQ(to_string(LinkStatus::kEmpty), "empty");
  EXPECT_STREQ(to_string(LinkStatus::kBusy), "busy");
  EXPECT_STREQ(to_string(LinkStatus::kDown), "down");
  EXPECT_STREQ(to_string(LinkStatus::kTooLong), "too_long");
  EXPECT_STREQ(to_string(LinkStatus::kError), "error");
  EXPECT_STREQ(to_string(static_cast<LinkStatus>(99)), "unknown");
}

TEST_F(LinkTest, DeliversToEveryOtherEndpointAtOnceWhenIdeal) {
  clock.set_ns(5 * kMs);
  ASSERT_EQ(send_numbered(network->endpoint(0), 7, 40), LinkStatus::kOk);
  ReceivedDatagram d;
  EXPECT_EQ(network->endpoint(0).receive(d), LinkStatus::kEmpty);
  const test::NumberedDatagram sent = numbered_datagram(7, 40);
  for (std::size_t i = 1; i < 3; ++i) {
    ASSERT_EQ(network->endpoint(i).receive(d), LinkStatus::kOk);
    ASSERT_EQ(d.length, 40U);
    EXPECT_TRUE(std::equal(d.data.begin(), d.data.begin() + 40, sent.data.begin()));
    EXPECT_EQ(d.receive_time_ns, 5 * kMs);
    EXPECT_EQ(network->endpoint(i).receive(d), LinkStatus::kEmpty);
    EXPECT_EQ(network->counters(i).delivered, 1U);
  }
  EXPECT_EQ(network->counters(0).sent, 1U);
  EXPECT_EQ(network->totals().delivered, 2U);
  EXPECT_EQ(network->stored(), 0U);  // the payload went back to the store with its last copy
}

TEST_F(LinkTest, RefusesOversizeAndNullAndAnswersDownOutOfRange) {
  const test::NumberedDatagram big = numbered_datagram(1, kMaxDatagramBytes);
  EXPECT_EQ(network->endpoint(0).send(big.data.data(), kMaxDatagramBytes + 1), LinkStatus::kTooLong);
  EXPECT_EQ(network->endpoint(0).send(nullptr, 3), LinkStatus::kError);
  EXPECT_EQ(network->counters(0).sent, 0U);
  EXPECT_EQ(network->endpoint(0).send(big.data.data(), kMaxDatagramBytes), LinkStatus::kOk);
  EXPECT_EQ(network->endpoint(0).send(nullptr, 0), LinkStatus::kOk);  // an empty datagram
  ReceivedDatagram d;
  ASSERT_EQ(network->endpoint(1).receive(d), LinkStatus::kOk);
  EXPECT_EQ(d.length, kMaxDatagramBytes);
  ASSERT_EQ(network->endpoint(1).receive(d), LinkStatus::kOk);
  EXPECT_EQ(d.length, 0U);
  EXPECT_EQ(network->endpoint(3).send(big.data.data(), 4), LinkStatus::kDown);
  EXPECT_EQ(network->endpoint(3).receive(d), LinkStatus::kDown);
  EXPECT_EQ(network->send_from(3, big.data.data(), 4), LinkStatus::kDown);
  EXPECT_EQ(network->counters(0).sent, 2U);
  EXPECT_EQ(network->counters(7).sent, 0U);
}

TEST(MemoryLinkNetworkSize, ClampsTheEndpointCount) {
  SimulatedClock clock;
  EXPECT_EQ(std::make_unique<MemoryLinkNetwork>(clock, 0, 1)->endpoint_count(), 1U);
  EXPECT_EQ(std::make_unique<MemoryLinkNetwork>(clock, 11, 1)->endpoint_count(),
            MemoryLinkNetwork::kMaxEndpoints);
  auto ten = std::make_unique<MemoryLinkNetwork>(clock, 10, 1);
  ASSERT_EQ(send_numbered(ten->endpoint(9), 3), LinkStatus::kOk);
  for (std::size_t i = 0; i < 9; ++i) EXPECT_EQ(ten->queued(i), 1U) << i;
  EXPECT_EQ(ten->queued(9), 0U);
}

TEST_F(LinkTest, DelayIsExact) {
  LinkImpairment s;
  s.delay_s = 0.1;
  ASSERT_TRUE(network->set_impairment_all(s));
  clock.set_ns(1'000 * kMs);
  ASSERT_EQ(send_numbered(network->endpoint(0), 1), LinkStatus::kOk);
  EXPECT_EQ(network->pending(), 2U);
  ReceivedDatagram d;
  clock.set_ns(1'100 * kMs - 1);
  EXPECT_EQ(network->endpoint(1).receive(d), LinkStatus::kEmpty);
  clock.set_ns(1'100 * kMs);
  ASSERT_EQ(network->endpoint(1).receive(d), LinkStatus::kOk);
  EXPECT_EQ(d.receive_time_ns, 1'100 * kMs);
  // Read late, still stamped with the arrival time, as a kernel stamps on reception.
  clock.set_ns(1'300 * kMs);
  ASSERT_EQ(network->endpoint(2).receive(d), LinkStatus::kOk);
  EXPECT_EQ(d.receive_time_ns, 1'100 * kMs);
  EXPECT_EQ(network->pending(), 0U);
}

TEST_F(LinkTest, JitterIsUniformWithinItsBoundsAndReorders) {
  LinkImpairment s;
  s.delay_s = 0.1;
  s.jitter_s = 0.02;
  ASSERT_TRUE(network->set_impairment_all(s));
  constexpr std::uint32_t kCount = 20'000;
  const std::vector<ReceivedDatagram> got = send_and_collect(kCount, kMs, 200 * kMs);
  ASSERT_EQ(got.size(), kCount);
  double sum_s = 0.0, min_s = 1.0, max_s = 0.0;
  std::uint64_t inversions = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    const std::int64_t sent_ns = (static_cast<std::int64_t>(number_of(got[i])) + 1) * kMs;
    const double latency_s = static_cast<double>(got[i].receive_time_ns - sent_ns) * 1e-9;
    EXPECT_GE(latency_s, 0.08 - 1e-9);
    EXPECT_LE(latency_s, 0.12 + 1e-9);
    sum_s += latency_s;
    min_s = std::min(min_s, latency_s);
    max_s = std::max(max_s, latency_s);
    if (i > 0) {
      EXPECT_GE(got[i].receive_time_ns, got[i - 1].receive_time_ns);  // queue in arrival order
      if (number_of(got[i]) < number_of(got[i - 1])) ++inversions;
    }
  }
  // Uniform on [0.08, 0.12] s: mean 0.1 s, standard deviation 0.04 / sqrt(12) s.
  const double sigma_mean_s = 0.04 / std::sqrt(12.0) / std::sqrt(double{kCount});
  EXPECT_NEAR(sum_s / kCount, 0.1, 5 * sigma_mean_s);
  EXPECT_LT(min_s, 0.0805);  // both ends reached
  EXPECT_GT(max_s, 0.1195);
  // 1 ms apart with +-20 ms of jitter: most neighbours swap.
  EXPECT_GT(inversions, kCount / 4);
  EXPECT_EQ(network->counters(1).reordered, 0U);  // jitter's reordering is not a reorder fault
}

TEST_F(LinkTest, JitterLargerThanTheDelayNeverArrivesBeforeTheSend) {
  LinkImpairment s;
  s.jitter_s = 0.01;
  ASSERT_TRUE(network->set_impairment_all(s));
  const std::vector<ReceivedDatagram> got = send_and_collect(2'000, kMs, 20 * kMs);
  ASSERT_EQ(got.size(), 2'000U);
  std::size_t at_once = 0;
  for (const ReceivedDatagram& d : got) {
    const std::int64_t sent_ns = (static_cast<std::int64_t>(number_of(d)) + 1) * kMs;
    EXPECT_GE(d.receive_time_ns, sent_ns);
    EXPECT_LE(d.receive_time_ns, sent_ns + 10 * kMs);
    if (d.receive_time_ns == sent_ns) ++at_once;
  }
  EXPECT_NEAR(static_cast<double>(at_once) / 2'000.0, 0.5, 5 * binomial_sigma(0.5, 2'000));
}

TEST_F(LinkTest, IndependentLossRateIsWithinItsBinomialBound) {
  LinkImpairment s;
  s.loss_probability = 0.1;
  ASSERT_TRUE(network->set_impairment_all(s));
  constexpr std::uint32_t kCount = 100'000;
  const std::vector<ReceivedDatagram> got = send_and_collect(kCount);
  const LinkNetworkCounters& c = network->counters(1);
  EXPECT_EQ(got.size() + c.lost_independent, kCount);
  EXPECT_EQ(c.delivered, got.size());
  EXPECT_EQ(c.lost_burst, 0U);
  const double rate = static_cast<double>(c.lost_independent) / kCount;
  EXPECT_NEAR(rate, 0.1, 4.5 * binomial_sigma(0.1, kCount));  // ~1e-5 chance of a false alarm
  // Endpoint 2's losses are drawn independently of endpoint 1's.
  EXPECT_NE(network->counters(2).lost_independent, c.lost_independent);
  EXPECT_NEAR(static_cast<double>(network->counters(2).lost_independent) / kCount, 0.1,
              4.5 * binomial_sigma(0.1, kCount));
}

TEST(GilbertElliottChain, FromMeanLossAndBurstLengthFollowsTheFormula) {
  const std::optional<GilbertElliott> chain = gilbert_elliott_from(0.1, 5.0);
  ASSERT_TRUE(chain.has_value());
  EXPECT_DOUBLE_EQ(chain->p_bad_to_good, 0.2);
  EXPECT_DOUBLE_EQ(chain->p_good_to_bad, 0.1 / (5.0 * 0.9));
  EXPECT_EQ(chain->loss_good, 0.0);
  EXPECT_EQ(chain->loss_bad, 1.0);
  EXPECT_NEAR(gilbert_elliott_mean_loss(*chain), 0.1, 1e-15);
  // At the bound p = L / (1 + L) every good spell lasts one datagram.
  const std::optional<GilbertElliott> edge = gilbert_elliott_from(0.5, 1.0);
  ASSERT_TRUE(edge.has_value());
  EXPECT_DOUBLE_EQ(edge->p_good_to_bad, 1.0);
  EXPECT_FALSE(gilbert_elliott_from(0.51, 1.0).has_value());
  EXPECT_FALSE(gilbert_elliott_from(1.0, 5.0).has_value());
  EXPECT_FALSE(gilbert_elliott_from(-0.1, 5.0).has_value());
  EXPECT_FALSE(gilbert_elliott_from(0.1, 0.9).has_value());
  EXPECT_FALSE(gilbert_elliott_from(0.1, 1001.0).has_value());
  EXPECT_FALSE(gilbert_elliott_from(std::nan(""), 5.0).has_value());
  const std::optional<GilbertElliott> none = gilbert_elliott_from(0.0, 5.0);
  ASSERT_TRUE(none.has_value());
  EXPECT_EQ(none->p_good_to_bad, 0.0);
  EXPECT_EQ(gilbert_elliott_mean_loss(GilbertElliott{}), 0.0);
}

struct BurstCase {
  double mean_loss;
  double mean_burst;
};

class GilbertElliottStatistics : public ::testing::TestWithParam<BurstCase> {};

// Over 200 000 datagrams the measured share lost and the mean length of runs of losses match the
// configured ones, within five standard deviations of each estimate (computed for the chain).
TEST_P(GilbertElliottStatistics, MeanLossAndMeanBurstLengthMatch) {
  const BurstCase bc = GetParam();
  SimulatedClock clock;
  auto network = std::make_unique<MemoryLinkNetwork>(clock, 2, kSeed);
  LinkImpairment s;
  s.burst = *gilbert_elliott_from(bc.mean_loss, bc.mean_burst);
  ASSERT_TRUE(network->set_impairment_all(s));
  constexpr std::uint32_t kCount = 200'000;
  std::uint64_t lost = 0, bursts = 0, run = 0, burst_datagrams = 0;
  ReceivedDatagram d;
  for (std::uint32_t n = 0; n < kCount; ++n) {
    clock.advance_ns(kMs);
    ASSERT_EQ(send_numbered(network->endpoint(0), n), LinkStatus::kOk);
    const bool arrived = network->endpoint(1).receive(d) == LinkStatus::kOk;
    EXPECT_EQ(network->in_burst(0, 1), !arrived);  // Gilbert's chain: lost exactly when bad
    if (!arrived) {
      ++lost;
      ++run;
    } else if (run > 0) {
      ++bursts;
      burst_datagrams += run;
      run = 0;
    }
  }
  EXPECT_EQ(network->counters(1).lost_burst, lost);
  EXPECT_EQ(network->counters(1).lost_independent, 0U);
  const double p = bc.mean_loss, l = bc.mean_burst;
  const double p_bg = 1.0 / l, p_gb = p / (l * (1.0 - p));
  // The share lost of a two-state chain: binomial variance times (1 + lambda) / (1 - lambda),
  // lambda = 1 - p_gb - p_bg its second eigenvalue (the correlation of successive states).
  const double lambda = 1.0 - p_gb - p_bg;
  const double sigma_loss = binomial_sigma(p, kCount) * std::sqrt((1.0 + lambda) / (1.0 - lambda));
  EXPECT_NEAR(static_cast<double>(lost) / kCount, p, 5 * sigma_loss);
  // A burst is a bad spell: geometric with mean L, standard deviation sqrt(1 - p_bg) / p_bg.
  ASSERT_GT(bursts, 100U);
  const double sigma_burst = std::sqrt(1.0 - p_bg) / p_bg / std::sqrt(static_cast<double>(bursts));
  EXPECT_NEAR(static_cast<double>(burst_datagrams) / static_cast<double>(bursts), l, 5 * sigma_burst);
}

INSTANTIATE_TEST_SUITE_P(Chains, GilbertElliottStatistics,
                         ::testing::Values(BurstCase{0.1, 5.0}, BurstCase{0.3, 20.0},
                                           BurstCase{0.02, 1.0}, BurstCase{0.5, 100.0}));

TEST_F(LinkTest, GilbertElliottWithBothStatesLossyCombinesTheirLosses) {
  LinkImpairment s;
  s.burst = {0.05, 0.2, 0.02, 0.6};
  ASSERT_TRUE(network->set_impairment_all(s));
  constexpr std::uint32_t kCount = 100'000;
  const std::vector<ReceivedDatagram> got = send_and_collect(kCount);
  const double expected = gilbert_elliott_mean_loss(s.burst);  // 0.8 * 0.02 + 0.2 * 0.6 = 0.136
  EXPECT_NEAR(expected, 0.136, 1e-12);
  EXPECT_EQ(got.size() + network->counters(1).lost_burst, kCount);
  EXPECT_NEAR(static_cast<double>(network->counters(1).lost_burst) / kCount, expected, 0.01);
}

TEST_F(LinkTest, BlackoutDropsEverythingSentInItsWindowAndNothingOutside) {
  LinkImpairment s;
  s.delay_s = 0.05;
  s.blackouts[0] = {1.0, 2.0};
  s.blackouts[1] = {2.5, 2.6};
  s.blackout_count = 2;
  ASSERT_TRUE(network->set_impairment_all(s));
  // One datagram every 10 ms, sent at 10 ms .. 3 s.
  const std::vector<ReceivedDatagram> got = send_and_collect(300, 10 * kMs, 100 * kMs);
  std::vector<bool> arrived(300, false);
  for (const ReceivedDatagram& d : got) {
    arrived[number_of(d)] = true;
    EXPECT_EQ(d.receive_time_ns, (static_cast<std::int64_t>(number_of(d)) + 1) * 10 * kMs + 50 * kMs);
  }
  for (std::uint32_t n = 0; n < 300; ++n) {
    const double sent_s = (n + 1) * 0.01;
    const bool dark = (sent_s >= 1.0 - 1e-9 && sent_s < 2.0 - 1e-9) || (sent_s >= 2.5 - 1e-9 && sent_s < 2.6 - 1e-9);
    EXPECT_EQ(arrived[n], !dark) << "sent at " << sent_s << " s";
  }
  EXPECT_EQ(network->counters(1).lost_blackout, 110U);
  EXPECT_EQ(network->counters(2).lost_blackout, 110U);
  EXPECT_EQ(got.size(), 190U);
}

TEST_F(LinkTest, DuplicatesArriveTwiceInARow) {
  LinkImpairment s;
  s.duplicate_probability = 0.2;
  ASSERT_TRUE(network->set_impairment_all(s));
  constexpr std::uint32_t kCount = 20'000;
  const std::vector<ReceivedDatagram> got = send_and_collect(kCount);
  const std::uint64_t duplicated = network->counters(1).duplicated;
  EXPECT_EQ(got.size(), kCount + duplicated);
  std::uint64_t repeats = 0;
  for (std::size_t i = 1; i < got.size(); ++i) {
    if (number_of(got[i]) == number_of(got[i - 1])) ++repeats;
    EXPECT_GE(number_of(got[i]), number_of(got[i - 1]));  // no other order change
  }
  EXPECT_EQ(repeats, duplicated);
  EXPECT_NEAR(static_cast<double>(duplicated) / kCount, 0.2, 5 * binomial_sigma(0.2, kCount));
}

TEST_F(LinkTest, ReorderSwapsWithTheNextDatagram) {
  LinkImpairment s;
  s.reorder_probability = 0.1;
  ASSERT_TRUE(network->set_impairment_all(s));
  constexpr std::uint32_t kCount = 20'000;
  const std::vector<ReceivedDatagram> got = send_and_collect(kCount);
  const std::uint64_t reordered = network->counters(1).reordered;
  std::uint64_t swaps = 0;
  for (std::size_t i = 1; i < got.size(); ++i) {
    if (number_of(got[i]) < number_of(got[i - 1])) {
      ++swaps;
      EXPECT_EQ(number_of(got[i]) + 1, number_of(got[i - 1]));  // neighbours only
      EXPECT_EQ(got[i].receive_time_ns, got[i - 1].receive_time_ns);  // arrives with its successor
    }
  }
  EXPECT_EQ(swaps, reordered);
  // A held datagram takes the next one as its partner, whose own roll is then moot: a swap starts
  // at a share p / (1 + p) of the datagrams.
  EXPECT_NEAR(static_cast<double>(reordered) / kCount, 0.1 / 1.1, 0.01);
  EXPECT_GE(got.size(), kCount - 1);  // at most the last one still held
}

TEST_F(LinkTest, CorruptionFlipsExactlyOneBit) {
  LinkImpairment s;
  s.corrupt_probability = 0.05;
  ASSERT_TRUE(network->set_impairment_all(s));
  constexpr std::uint32_t kCount = 20'000;
  const std::vector<ReceivedDatagram> got = send_and_collect(kCount, kMs, 0, 64);
  ASSERT_EQ(got.size(), kCount);
  std::uint64_t flipped = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    const test::NumberedDatagram sent = numbered_datagram(static_cast<std::uint32_t>(i), 64);
    ASSERT_EQ(got[i].length, 64U);
    int bits = 0;
    for (std::size_t b = 0; b < 64; ++b) bits += std::popcount(static_cast<unsigned>(got[i].data[b] ^ sent.data[b]));
    EXPECT_LE(bits, 1);
    flipped += static_cast<std::uint64_t>(bits);
  }
  EXPECT_EQ(flipped, network->counters(1).corrupted);
  EXPECT_NEAR(static_cast<double>(flipped) / kCount, 0.05, 5 * binomial_sigma(0.05, kCount));
  // An empty datagram has nothing to flip.
  s.corrupt_probability = 1.0;
  ASSERT_TRUE(network->set_impairment_all(s));
  const std::uint64_t before = network->counters(1).corrupted;
  ASSERT_EQ(network->endpoint(0).send(nullptr, 0), LinkStatus::kOk);
  ReceivedDatagram d;
  ASSERT_EQ(network->endpoint(1).receive(d), LinkStatus::kOk);
  EXPECT_EQ(d.length, 0U);
  EXPECT_EQ(network->counters(1).corrupted, before);
}

TEST_F(LinkTest, ImpairmentIsPerDirectedPair) {
  LinkImpairment cut;
  cut.loss_probability = 1.0;
  ASSERT_TRUE(network->set_impairment(0, 1, cut));
  EXPECT_EQ(network->impairment(0, 1).loss_probability, 1.0);
  EXPECT_EQ(network->impairment(1, 0).loss_probability, 0.0);
  for (std::uint32_t n = 0; n < 10; ++n) {
    ASSERT_EQ(send_numbered(network->endpoint(0), n), LinkStatus::kOk);
    ASSERT_EQ(send_numbered(network->endpoint(1), 100 + n), LinkStatus::kOk);
  }
  EXPECT_EQ(network->queued(1), 0U);   // 0 -> 1 cut
  EXPECT_EQ(network->queued(2), 20U);  // 0 -> 2 and 1 -> 2 ideal
  EXPECT_EQ(network->queued(0), 10U);  // 1 -> 0 ideal
  EXPECT_EQ(network->counters(1).lost_independent, 10U);
}

TEST_F(LinkTest, InvalidImpairmentsAreRefusedAndChangeNothing) {
  LinkImpairment good;
  good.delay_s = 0.2;
  ASSERT_TRUE(network->set_impairment(0, 1, good));
  LinkImpairment bad = good;
  bad.loss_probability = 1.5;
  EXPECT_FALSE(network->set_impairment(0, 1, bad));
  EXPECT_FALSE(network->set_impairment_all(bad));
  bad = good;
  bad.delay_s = std::nan("");
  EXPECT_FALSE(network->set_impairment(0, 1, bad));
  bad = good;
  bad.jitter_s = kMaxLinkDelayS + 1.0;
  EXPECT_FALSE(network->set_impairment(0, 1, bad));
  bad = good;
  bad.burst.p_bad_to_good = -0.1;
  EXPECT_FALSE(network->set_impairment(0, 1, bad));
  bad = good;
  bad.blackout_count = 1;
  bad.blackouts[0] = {3.0, 3.0};  // empty window
  EXPECT_FALSE(network->set_impairment(0, 1, bad));
  bad.blackout_count = kMaxBlackouts + 1;
  EXPECT_FALSE(network->set_impairment(0, 1, bad));
  EXPECT_FALSE(network->set_impairment(1, 1, good));  // no pair to itself
  EXPECT_FALSE(network->set_impairment(0, 3, good));
  EXPECT_EQ(network->impairment(0, 1).delay_s, 0.2);
  EXPECT_EQ(network->impairment(0, 2).delay_s, 0.0);
  EXPECT_EQ(network->impairment(5, 1).delay_s, 0.0);
}

TEST_F(LinkTest, FullQueuesAndPendingBufferOverflowAndCount) {
  // Nobody reads: endpoint 1's queue fills up.
  const std::size_t extra = 10;
  for (std::uint32_t n = 0; n < MemoryLinkNetwork::kQueueDatagrams + extra; ++n) {
    ASSERT_EQ(send_numbered(network->endpoint(0), n), LinkStatus::kOk);
  }
  EXPECT_EQ(network->queued(1), MemoryLinkNetwork::kQueueDatagrams);
  EXPECT_EQ(network->counters(1).overflowed, extra);
  std::vector<ReceivedDatagram> got = drain(1);
  ASSERT_EQ(got.size(), MemoryLinkNetwork::kQueueDatagrams);
  EXPECT_EQ(number_of(got.back()), MemoryLinkNetwork::kQueueDatagrams - 1);  // the newest refused
  drain(2);
  EXPECT_EQ(network->stored(), 0U);

  // In flight for a second: the shared payload store runs out first (one payload per send).
  LinkImpairment s;
  s.delay_s = 1.0;
  ASSERT_TRUE(network->set_impairment_all(s));
  const std::uint32_t sends = MemoryLinkNetwork::kStoredDatagrams + 20;
  for (std::uint32_t n = 0; n < sends; ++n) ASSERT_EQ(send_numbered(network->endpoint(0), n), LinkStatus::kOk);
  EXPECT_EQ(network->stored(), MemoryLinkNetwork::kStoredDatagrams);
  EXPECT_EQ(network->pending(), 2 * MemoryLinkNetwork::kStoredDatagrams);
  EXPECT_EQ(network->counters(1).overflowed, extra + 20);
  EXPECT_EQ(network->counters(2).overflowed, extra + 20);
  clock.advance_ns(1'000 * kMs);
  got = drain(1);
  EXPECT_EQ(got.size(), std::min(MemoryLinkNetwork::kQueueDatagrams, MemoryLinkNetwork::kStoredDatagrams));
}

TEST(MemoryLinkNetworkPending, ThePendingBufferOverflowsAndCounts) {
  // Ten endpoints, nine deliveries per send: the pending buffer fills before the store.
  SimulatedClock clock;
  auto network = std::make_unique<MemoryLinkNetwork>(clock, 10, kSeed);
  LinkImpairment s;
  s.delay_s = 1.0;
  ASSERT_TRUE(network->set_impairment_all(s));
  const std::size_t sends = MemoryLinkNetwork::kPendingDeliveries / 9 + 1;  // 228: 2052 deliveries
  for (std::uint32_t n = 0; n < sends; ++n) ASSERT_EQ(send_numbered(network->endpoint(0), n), LinkStatus::kOk);
  EXPECT_EQ(network->pending(), MemoryLinkNetwork::kPendingDeliveries);
  EXPECT_EQ(network->totals().overflowed, sends * 9 - MemoryLinkNetwork::kPendingDeliveries);
  clock.advance_ns(1'000 * kMs);
  std::size_t received = 0;
  ReceivedDatagram d;
  for (std::size_t e = 1; e < 10; ++e) {
    while (network->endpoint(e).receive(d) == LinkStatus::kOk) ++received;
  }
  EXPECT_EQ(received, MemoryLinkNetwork::kPendingDeliveries);
  EXPECT_EQ(network->stored(), 0U);  // every reference returned
}

// Every impairment at once, the same seed twice: the same datagrams at the same times, the same
// counters; another seed: another run.
struct Trace {
  std::vector<std::uint32_t> numbers;
  std::vector<std::int64_t> times_ns;
  std::vector<std::uint8_t> first_bytes;
  LinkNetworkCounters totals;
  std::size_t stored_at_end = 0;
};

Trace run_everything(std::uint64_t seed) {
  SimulatedClock clock;
  auto network = std::make_unique<MemoryLinkNetwork>(clock, 4, seed);
  LinkImpairment s;
  s.delay_s = 0.05;
  s.jitter_s = 0.01;
  s.loss_probability = 0.05;
  s.burst = *gilbert_elliott_from(0.1, 4.0);
  s.duplicate_probability = 0.05;
  s.reorder_probability = 0.05;
  s.corrupt_probability = 0.05;
  s.blackouts[0] = {2.0, 2.5};
  s.blackout_count = 1;
  EXPECT_TRUE(network->set_impairment_all(s));
  Trace trace;
  ReceivedDatagram d;
  for (std::uint32_t n = 0; n < 5'000; ++n) {
    clock.advance_ns(kMs);
    send_numbered(network->endpoint(n % 4), n, 24);
    for (std::size_t e = 0; e < 4; ++e) {
      while (network->endpoint(e).receive(d) == LinkStatus::kOk) {
        trace.numbers.push_back(number_of(d));
        trace.times_ns.push_back(d.receive_time_ns);
        for (std::size_t b = 0; b < d.length; ++b) trace.first_bytes.push_back(d.data[b]);
      }
    }
  }
  clock.advance_ns(100 * kMs);
  for (std::size_t e = 0; e < 4; ++e) {
    while (network->endpoint(e).receive(d) == LinkStatus::kOk) trace.numbers.push_back(number_of(d));
  }
  trace.totals = network->totals();
  trace.stored_at_end = network->stored();
  EXPECT_EQ(network->pending(), 0U);
  return trace;
}

TEST(MemoryLinkNetworkDeterminism, SameSeedSameRunOtherSeedOtherRun) {
  const Trace a = run_everything(kSeed);
  const Trace b = run_everything(kSeed);
  const Trace c = run_everything(kSeed + 1);
  EXPECT_EQ(a.numbers, b.numbers);
  EXPECT_EQ(a.times_ns, b.times_ns);
  EXPECT_EQ(a.first_bytes, b.first_bytes);
  EXPECT_EQ(a.totals.delivered, b.totals.delivered);
  EXPECT_EQ(a.totals.lost_burst, b.totals.lost_burst);
  EXPECT_EQ(a.totals.corrupted, b.totals.corrupted);
  EXPECT_NE(a.numbers, c.numbers);
  // Every kind happened, and nothing leaked: at most one payload per endpoint still held for a
  // reorder that never found its successor.
  EXPECT_GT(a.totals.lost_independent, 0U);
  EXPECT_GT(a.totals.lost_burst, 0U);
  EXPECT_GT(a.totals.lost_blackout, 0U);
  EXPECT_GT(a.totals.duplicated, 0U);
  EXPECT_GT(a.totals.reordered, 0U);
  EXPECT_GT(a.totals.corrupted, 0U);
  EXPECT_EQ(a.totals.overflowed, 0U);
  EXPECT_EQ(a.totals.sent, 5'000U);
  EXPECT_LE(a.stored_at_end, 4U);
  EXPECT_EQ(a.numbers.size(), a.totals.delivered);
}

TEST(MemoryLinkNetworkDeterminism, SetSeedRestartsTheSequenceAndTheChains) {
  SimulatedClock clock;
  auto network = std::make_unique<MemoryLinkNetwork>(clock, 2, kSeed);
  LinkImpairment s;
  s.burst = *gilbert_elliott_from(0.3, 5.0);
  ASSERT_TRUE(network->set_impairment_all(s));
  auto pattern = [&] {
    std::vector<bool> arrived;
    ReceivedDatagram d;
    for (std::uint32_t n = 0; n < 500; ++n) {
      send_numbered(network->endpoint(0), n);
      arrived.push_back(network->endpoint(1).receive(d) == LinkStatus::kOk);
    }
    return arrived;
  };
  const std::vector<bool> first = pattern();
  network->set_seed(kSeed);
  EXPECT_FALSE(network->in_burst(0, 1));
  EXPECT_EQ(pattern(), first);
}

}  // namespace
}  // namespace usv::hal::memory_fleet_link_test
