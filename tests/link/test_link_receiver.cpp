// LinkReceiver and LinkSender: every status reachable and counted, the order of the checks, the
// replay window moved only by accepted datagrams, the sender's sequence numbers.
#include <gtest/gtest.h>

#include <cstring>

#include "link/link_receiver.hpp"
#include "link/link_sender.hpp"
#include "link_test_support.hpp"

namespace usv::link::test {
namespace receiver_tests {

// Vessel 1 of a three-vessel fleet 7 whose leader is 0; max age 1 s, 0.25 s of clock tolerance.
ReceiverConfig follower_config() {
  ReceiverConfig c;
  c.own_id = 1;
  c.leader_id = 0;
  c.fleet_id = 7;
  c.vessel_count = 3;
  c.max_age_s = 1.0;
  c.max_future_s = 0.25;
  return c;
}

class LinkReceiverTest : public ::testing::Test {
 protected:
  void SetUp() override { expect_crypto_ready(); }

  ReceiveStatus offer(const Bytes& d, std::int64_t now = kNowNs) { return rx.accept(d.data(), d.size(), now, out); }

  FleetKey key{test_key_bytes()};
  FleetKey other_key{other_key_bytes()};
  LinkReceiver rx{key, follower_config()};
  Received out;
};

TEST_F(LinkReceiverTest, StatusValuesArePinned) {
  EXPECT_EQ(static_cast<int>(ReceiveStatus::kAccepted), 0);
  EXPECT_EQ(static_cast<int>(ReceiveStatus::kMalformed), 1);
  EXPECT_EQ(static_cast<int>(ReceiveStatus::kBadMac), 2);
  EXPECT_EQ(static_cast<int>(ReceiveStatus::kUnknownSender), 3);
  EXPECT_EQ(static_cast<int>(ReceiveStatus::kOwnId), 4);
  EXPECT_EQ(static_cast<int>(ReceiveStatus::kWrongRole), 5);
  EXPECT_EQ(static_cast<int>(ReceiveStatus::kReplayed), 6);
  EXPECT_EQ(static_cast<int>(ReceiveStatus::kTooOld), 7);
  EXPECT_EQ(static_cast<int>(ReceiveStatus::kFromTheFuture), 8);
  EXPECT_STREQ(to_string(ReceiveStatus::kFromTheFuture), "from_the_future");
  EXPECT_STREQ(to_string(ReceiveStatus::kBadMac), "bad_mac");
}

TEST_F(LinkReceiverTest, AcceptsTheLeadersTrajectoryAndEveryOtherVesselsBeacon) {
  const LeaderTrajectory t = sample_trajectory();
  ASSERT_EQ(offer(build(key, 0, 10, kNowNs - 30 * kMsNs, t)), ReceiveStatus::kAccepted);
  EXPECT_EQ(out.header.type, MessageType::kLeaderTrajectory);
  EXPECT_EQ(out.header.sender_id, 0);
  EXPECT_EQ(out.header.sequence, 10u);
  EXPECT_EQ(out.header.send_time_ns, kNowNs - 30 * kMsNs);
  EXPECT_EQ(out.trajectory.count, 11);
  EXPECT_EQ(out.trajectory.time_s, t.time_s);
  EXPECT_NEAR(out.trajectory.points[10].x_m, t.points[10].x_m, 0.5e-3);
  EXPECT_NEAR(out.trajectory.points[4].heading_rate_radps, t.points[4].heading_rate_radps, 1e-4);

  const StateBeacon b = sample_beacon();
  for (std::uint8_t sender : {std::uint8_t{0}, std::uint8_t{2}}) {
    ASSERT_EQ(offer(build(key, sender, 20, kNowNs, b)), ReceiveStatus::kAccepted);
    EXPECT_EQ(out.header.type, MessageType::kStateBeacon);
    EXPECT_EQ(out.header.sender_id, sender);
    EXPECT_EQ(out.beacon.mode, VesselMode::kDegraded);
    EXPECT_EQ(out.beacon.stride_s, 0.05);
    EXPECT_NEAR(out.beacon.points[20].y_m, b.points[20].y_m, 0.5e-3);
  }
  EXPECT_EQ(rx.counters().accepted, 3u);
  EXPECT_EQ(rx.counters().total(), 3u);
  EXPECT_EQ(rx.window(0).highest(), 20u) << "one window per sender, both message types";
  EXPECT_EQ(rx.window(2).highest(), 20u);
  EXPECT_TRUE(rx.window(1).empty());
}

// One datagram per status, each counted once in its own counter and nowhere else.
TEST_F(LinkReceiverTest, EveryStatusIsReachableAndCountedOnce) {
  struct Case {
    const char* what;
    Bytes datagram;
    std::int64_t now;
    ReceiveStatus expected;
  };
  const StateBeacon b = sample_beacon(5);
  Bytes bad_field = build(key, 2, 1, kNowNs, b);
  bad_field[kHeaderBytes + 14] = 7;  // mode 7, correctly signed: a field the format checks cannot see
  resign(key, bad_field);
  Bytes flipped_tag = build(key, 2, 2, kNowNs, b);
  flipped_tag.back() ^= 0x01;
  Bytes sender_200 = build(key, 2, 9, kNowNs, b);  // no LinkSender takes id 200: edited and re-signed
  sender_200[6] = 200;
  resign(key, sender_200);
  const std::vector<Case> cases = {
      {"accepted", build(key, 2, 3, kNowNs, b), kNowNs, ReceiveStatus::kAccepted},
      {"short", Bytes(41, 0x55), kNowNs, ReceiveStatus::kMalformed},
      {"bad field", bad_field, kNowNs, ReceiveStatus::kMalformed},
      {"bit in the tag", flipped_tag, kNowNs, ReceiveStatus::kBadMac},
      {"another key", build(other_key, 2, 4, kNowNs, b), kNowNs, ReceiveStatus::kBadMac},
      {"sender 3 of 3", build(key, 3, 1, kNowNs, b), kNowNs, ReceiveStatus::kUnknownSender},
      {"sender 200", sender_200, kNowNs, ReceiveStatus::kUnknownSender},
      {"another fleet", build(key, 2, 5, kNowNs, b, 8), kNowNs, ReceiveStatus::kUnknownSender},
      {"own id", build(key, 1, 1, kNowNs, b), kNowNs, ReceiveStatus::kOwnId},
      {"trajectory from 2", build(key, 2, 6, kNowNs, sample_trajectory()), kNowNs, ReceiveStatus::kWrongRole},
      {"replayed", build(key, 2, 3, kNowNs, b), kNowNs, ReceiveStatus::kReplayed},
      {"too old", build(key, 2, 7, kNowNs - 1000 * kMsNs - 1, b), kNowNs, ReceiveStatus::kTooOld},
      {"from the future", build(key, 2, 8, kNowNs + 250 * kMsNs + 1, b), kNowNs, ReceiveStatus::kFromTheFuture},
  };
  std::uint64_t seen[kReceiveStatusCount] = {};
  for (const Case& c : cases) {
    const ReceiverCounters before = rx.counters();
    EXPECT_EQ(offer(c.datagram, c.now), c.expected) << c.what;
    ++seen[static_cast<std::size_t>(c.expected)];
    for (std::size_t s = 0; s < kReceiveStatusCount; ++s) {
      const auto status = static_cast<ReceiveStatus>(s);
      const std::uint64_t grew = rx.counters().of(status) - before.of(status);
      EXPECT_EQ(grew, s == static_cast<std::size_t>(c.expected) ? 1u : 0u) << c.what << " / " << to_string(status);
    }
  }
  for (std::size_t s = 0; s < kReceiveStatusCount; ++s) {
    EXPECT_GT(seen[s], 0u) << to_string(static_cast<ReceiveStatus>(s)) << " never reached";
    EXPECT_EQ(rx.counters().of(static_cast<ReceiveStatus>(s)), seen[s]);
  }
  EXPECT_EQ(rx.counters().total(), cases.size());
}

TEST_F(LinkReceiverTest, AgeAndClockToleranceAreInclusiveBounds) {
  const StateBeacon b = sample_beacon(0);
  EXPECT_EQ(offer(build(key, 2, 1, kNowNs - 1000 * kMsNs, b)), ReceiveStatus::kAccepted);  // exactly 1 s old
  EXPECT_EQ(offer(build(key, 2, 2, kNowNs - 1000 * kMsNs - 1, b)), ReceiveStatus::kTooOld);
  EXPECT_EQ(offer(build(key, 2, 3, kNowNs + 250 * kMsNs, b)), ReceiveStatus::kAccepted);  // 0.25 s ahead
  EXPECT_EQ(offer(build(key, 2, 4, kNowNs + 250 * kMsNs + 1, b)), ReceiveStatus::kFromTheFuture);
  // Extreme times neither overflow nor pass.
  EXPECT_EQ(offer(build(key, 2, 5, INT64_MIN, b)), ReceiveStatus::kTooOld);
  EXPECT_EQ(offer(build(key, 2, 6, INT64_MAX, b)), ReceiveStatus::kFromTheFuture);
  EXPECT_EQ(offer(build(key, 2, 7, INT64_MAX, b), INT64_MIN), ReceiveStatus::kFromTheFuture);
  EXPECT_EQ(offer(build(key, 2, 8, INT64_MIN, b), INT64_MAX), ReceiveStatus::kTooOld);
}

TEST_F(LinkReceiverTest, RefusedDatagramsLeaveTheWindowAndTheOutputAlone) {
  const StateBeacon b = sample_beacon(3);
  out.header.sequence = 4242;
  out.beacon.x_m = -1.0;
  // Authenticated but refused late (too old, from the future, wrong role, own id): nothing moves.
  EXPECT_EQ(offer(build(key, 2, 500, kNowNs - 2000 * kMsNs, b)), ReceiveStatus::kTooOld);
  EXPECT_EQ(offer(build(key, 2, 900, kNowNs + 1000 * kMsNs, b)), ReceiveStatus::kFromTheFuture);
  EXPECT_EQ(offer(build(key, 2, 901, kNowNs, sample_trajectory())), ReceiveStatus::kWrongRole);
  Bytes forged = build(other_key, 2, 902, kNowNs, b);
  EXPECT_EQ(offer(forged), ReceiveStatus::kBadMac);
  EXPECT_TRUE(rx.window(2).empty());
  EXPECT_EQ(out.header.sequence, 4242u);
  EXPECT_EQ(out.beacon.x_m, -1.0);
  // The sender's next real datagram, numbered below the refused ones, is still fresh.
  EXPECT_EQ(offer(build(key, 2, 501, kNowNs, b)), ReceiveStatus::kAccepted);
  EXPECT_EQ(rx.window(2).highest(), 501u);
  EXPECT_EQ(out.header.sequence, 501u);
}

TEST_F(LinkReceiverTest, TheTagIsCheckedBeforeAnythingItCovers) {
  const StateBeacon b = sample_beacon(1);
  // Own id, unknown sender, wrong role, a replay and a stale time, each with a bad tag: bad MAC.
  for (Bytes d : {build(key, 1, 1, kNowNs, b), build(key, 5, 1, kNowNs, b), build(key, 2, 1, kNowNs, sample_trajectory()),
                  build(key, 2, 1, kNowNs - 5000 * kMsNs, b)}) {
    d[kHeaderBytes] ^= 0x80;
    EXPECT_EQ(offer(d), ReceiveStatus::kBadMac);
  }
  EXPECT_EQ(rx.counters().bad_mac, 4u);
  // Of the checks after the tag: own id before role, replay before age.
  EXPECT_EQ(offer(build(key, 1, 1, kNowNs, sample_trajectory())), ReceiveStatus::kOwnId);
  const Bytes d = build(key, 2, 77, kNowNs, b);
  ASSERT_EQ(offer(d), ReceiveStatus::kAccepted);
  EXPECT_EQ(offer(d, kNowNs + 5000 * kMsNs), ReceiveStatus::kReplayed);
}

TEST_F(LinkReceiverTest, ReorderedDatagramsAreAcceptedOnceAndDuplicatesRefused) {
  const StateBeacon b = sample_beacon(2);
  std::vector<Bytes> sent;
  for (std::uint64_t s = 1; s <= 70; ++s) sent.push_back(build(key, 0, s, kNowNs - static_cast<std::int64_t>(s), b));
  // 70 first, then 69 .. 7 late (within 63), then 6 (64 below 70: at the bottom).
  EXPECT_EQ(offer(sent[69]), ReceiveStatus::kAccepted);
  for (int i = 68; i >= 6; --i) EXPECT_EQ(offer(sent[static_cast<std::size_t>(i)]), ReceiveStatus::kAccepted) << i;
  EXPECT_EQ(offer(sent[5]), ReceiveStatus::kReplayed);
  for (int i = 69; i >= 6; --i) EXPECT_EQ(offer(sent[static_cast<std::size_t>(i)]), ReceiveStatus::kReplayed) << i;
  EXPECT_EQ(rx.counters().accepted, 64u);
}

TEST_F(LinkReceiverTest, ARestartedSenderContinuesAboveItsOldNumbers) {
  const StateBeacon b = sample_beacon(0);
  LinkSender first(key, SenderConfig{7, 2}, sequence_start_from_gnss(kNowNs - 60'000 * kMsNs));
  Bytes d(kMaxDatagramBytes);
  std::size_t n = 0;
  for (int i = 0; i < 100; ++i) {
    ASSERT_EQ(first.build(b, kNowNs - 60'000 * kMsNs, d.data(), d.size(), n), EncodeStatus::kOk);
    ASSERT_EQ(rx.accept(d.data(), n, kNowNs - 60'000 * kMsNs, out), ReceiveStatus::kAccepted);
  }
  // A minute later the vessel restarts: new sender, numbers from its GNSS time.
  LinkSender second(key, SenderConfig{7, 2}, sequence_start_from_gnss(kNowNs));
  EXPECT_GT(second.next_sequence(), first.next_sequence());
  ASSERT_EQ(second.build(b, kNowNs, d.data(), d.size(), n), EncodeStatus::kOk);
  EXPECT_EQ(rx.accept(d.data(), n, kNowNs, out), ReceiveStatus::kAccepted);
}

TEST_F(LinkReceiverTest, AnInvalidConfigurationFailsClosed) {
  ReceiverConfig bad = follower_config();
  bad.own_id = 3;  // not below vessel_count
  EXPECT_FALSE(receiver_config_valid(bad));
  LinkReceiver closed(key, bad);
  const Bytes d = build(key, 0, 1, kNowNs, sample_trajectory());
  EXPECT_EQ(closed.accept(d.data(), d.size(), kNowNs, out), ReceiveStatus::kUnknownSender);

  EXPECT_TRUE(receiver_config_valid(follower_config()));
  for (auto edit : {+[](ReceiverConfig& c) { c.vessel_count = 0; }, +[](ReceiverConfig& c) { c.vessel_count = 10; },
                    +[](ReceiverConfig& c) { c.leader_id = 3; }, +[](ReceiverConfig& c) { c.max_age_s = 0.0; },
                    +[](ReceiverConfig& c) { c.max_age_s = 1e9; }, +[](ReceiverConfig& c) { c.max_future_s = -0.1; },
                    +[](ReceiverConfig& c) { c.max_future_s = __builtin_nan(""); }}) {
    ReceiverConfig c = follower_config();
    edit(c);
    EXPECT_FALSE(receiver_config_valid(c));
  }
}

TEST(LinkSender, NumbersEveryDatagramOnceInIncreasingOrder) {
  expect_crypto_ready();
  const FleetKey key(test_key_bytes());
  LinkSender s(key, SenderConfig{7, 0}, 41);
  Bytes d(kMaxDatagramBytes);
  std::size_t n = 0;
  std::uint64_t previous = 0;
  for (int i = 0; i < 10; ++i) {
    const EncodeStatus st = i % 2 == 0 ? s.build(sample_trajectory(), kNowNs, d.data(), d.size(), n)
                                       : s.build(sample_beacon(), kNowNs, d.data(), d.size(), n);
    ASSERT_EQ(st, EncodeStatus::kOk);
    DatagramHeader h;
    ASSERT_EQ(parse_header(d.data(), n, h), DecodeStatus::kOk);
    EXPECT_EQ(h.sequence, 41u + static_cast<std::uint64_t>(i));
    if (i > 0) {
      EXPECT_GT(h.sequence, previous);
    }
    previous = h.sequence;
    EXPECT_TRUE(tag_matches(key, d.data(), n - kTagBytes, d.data() + n - kTagBytes));
  }
  // A refused message neither writes nor uses a number.
  LeaderTrajectory bad = sample_trajectory();
  bad.points[0].x_m = __builtin_nan("");
  Bytes untouched(kMaxDatagramBytes, 0xEE);
  n = 5;
  EXPECT_EQ(s.build(bad, kNowNs, untouched.data(), untouched.size(), n), EncodeStatus::kNotFinite);
  EXPECT_EQ(s.build(sample_trajectory(), kNowNs, untouched.data(), kMaxTrajectoryDatagramBytes - 1, n),
            EncodeStatus::kBufferTooSmall);
  EXPECT_EQ(untouched, Bytes(kMaxDatagramBytes, 0xEE));
  EXPECT_EQ(n, 5u);
  EXPECT_EQ(s.next_sequence(), 51u);
  EXPECT_EQ(s.build(sample_trajectory(), kNowNs, d.data(), kMaxTrajectoryDatagramBytes, n), EncodeStatus::kOk);
  EXPECT_EQ(n, kMaxTrajectoryDatagramBytes);
}

TEST(LinkSender, StopsAtTheLastNumberInsteadOfWrapping) {
  expect_crypto_ready();
  const FleetKey key(test_key_bytes());
  LinkSender s(key, SenderConfig{7, 2}, UINT64_MAX - 1);
  Bytes d(kMaxDatagramBytes);
  std::size_t n = 0;
  EXPECT_EQ(s.build(sample_beacon(), kNowNs, d.data(), d.size(), n), EncodeStatus::kOk);
  EXPECT_EQ(s.build(sample_beacon(), kNowNs, d.data(), d.size(), n), EncodeStatus::kOk);
  DatagramHeader h;
  ASSERT_EQ(parse_header(d.data(), n, h), DecodeStatus::kOk);
  EXPECT_EQ(h.sequence, UINT64_MAX);
  EXPECT_TRUE(s.exhausted());
  EXPECT_EQ(s.build(sample_beacon(), kNowNs, d.data(), d.size(), n), EncodeStatus::kSequenceExhausted);
  EXPECT_EQ(s.build(sample_trajectory(), kNowNs, d.data(), d.size(), n), EncodeStatus::kSequenceExhausted);
}

TEST(LinkSender, RefusesAnIdOutsideTheFleetsRange) {
  const FleetKey key(test_key_bytes());
  LinkSender s(key, SenderConfig{7, kMaxVessels}, 1);
  Bytes d(kMaxDatagramBytes);
  std::size_t n = 0;
  EXPECT_EQ(s.build(sample_beacon(), kNowNs, d.data(), d.size(), n), EncodeStatus::kBadConfig);
  EXPECT_EQ(s.next_sequence(), 1u);
}

TEST(LinkSender, SequenceStartIsGnssMicroseconds) {
  EXPECT_EQ(sequence_start_from_gnss(kNowNs), 1'800'000'000'000'000u);
  EXPECT_EQ(sequence_start_from_gnss(1999), 1u);
  EXPECT_EQ(sequence_start_from_gnss(-5), 0u);
}

TEST(FleetKeyTag, TagsDependOnKeyAndEveryByte) {
  expect_crypto_ready();
  const FleetKey a(test_key_bytes());
  const FleetKey b(other_key_bytes());
  const std::uint8_t msg[3] = {1, 2, 3};
  std::uint8_t ta[kTagBytes], tb[kTagBytes], tc[kTagBytes];
  compute_tag(a, msg, 3, ta);
  compute_tag(b, msg, 3, tb);
  compute_tag(a, msg, 2, tc);
  EXPECT_NE(std::memcmp(ta, tb, kTagBytes), 0);
  EXPECT_NE(std::memcmp(ta, tc, kTagBytes), 0);
  EXPECT_TRUE(tag_matches(a, msg, 3, ta));
  EXPECT_FALSE(tag_matches(b, msg, 3, ta));
  ta[kTagBytes - 1] ^= 0x40;  // the last byte of the truncated tag counts
  EXPECT_FALSE(tag_matches(a, msg, 3, ta));
}

// RFC 4231 test case 2 ("Jefe"), HMAC-SHA-512 truncated to 256 bits, with the key zero-padded to
// 32 bytes (HMAC pads short keys with zeros): libsodium's HMAC-SHA-512-256 is the standard one.
TEST(FleetKeyTag, IsHmacSha512TruncatedAsInRfc4231) {
  expect_crypto_ready();
  std::uint8_t k[kKeyBytes] = {'J', 'e', 'f', 'e'};
  const FleetKey key(k);
  const char* data = "what do ya want for nothing?";
  std::uint8_t tag[kTagBytes];
  compute_tag(key, reinterpret_cast<const std::uint8_t*>(data), std::strlen(data), tag);
  const std::uint8_t expected[kTagBytes] = {0x16, 0x4b, 0x7a, 0x7b, 0xfc, 0xf8, 0x19, 0xe2,
                                            0xe3, 0x95, 0xfb, 0xe7, 0x3b, 0x56, 0xe0, 0xa3};
  EXPECT_EQ(std::memcmp(tag, expected, kTagBytes), 0);
}

TEST(FleetKeyTag, KeyIsWipedOnWipeAndOnDestruction) {
  expect_crypto_ready();
  FleetKey key(test_key_bytes());
  EXPECT_TRUE(key.loaded());
  EXPECT_EQ(std::memcmp(key.bytes(), test_key_bytes(), kKeyBytes), 0);
  key.wipe();
  EXPECT_FALSE(key.loaded());
  for (std::size_t i = 0; i < kKeyBytes; ++i) EXPECT_EQ(key.bytes()[i], 0) << i;

  alignas(FleetKey) unsigned char storage[sizeof(FleetKey)];
  auto* k = new (storage) FleetKey(test_key_bytes());
  const std::uint8_t* where = k->bytes();
  const std::size_t offset = static_cast<std::size_t>(where - reinterpret_cast<const std::uint8_t*>(storage));
  k->~FleetKey();
  for (std::size_t i = 0; i < kKeyBytes; ++i) EXPECT_EQ(storage[offset + i], 0) << i;
}

}  // namespace receiver_tests
}  // namespace usv::link::test
