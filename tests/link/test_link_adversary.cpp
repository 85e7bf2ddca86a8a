// 100 000 datagrams from the open air, valid ones interleaved with forged, replayed, truncated,
// bit-flipped, wrong-role and own-id ones (fixed seed): no invalid datagram is accepted, every
// valid one is, and the counters add up.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <deque>
#include <random>
#include <string>

#include "link/link_receiver.hpp"
#include "link/link_sender.hpp"
#include "link_test_support.hpp"

namespace usv::link::test {
namespace adversary_tests {

enum Kind : int {
  kValid,          // fresh, from a fleet member, the right role
  kValidLate,      // fresh, held back 1..20 datagrams (reordered within the window)
  kRandomBytes,    // forged: random length and bytes
  kForgedHeader,   // forged: well-formed, signed with a key that is not the fleet's
  kRandomMac,      // a real datagram with its tag replaced by random bytes
  kReplayCopy,     // an exact copy of a datagram accepted earlier
  kReusedNumber,   // validly signed (a restarted sender) with a number accepted earlier
  kTruncated,      // a real datagram cut short
  kBitFlip,        // a real datagram with one bit flipped (header, payload or tag)
  kWrongRole,      // validly signed trajectory from a follower
  kOwnIdFromAir,   // validly signed, carrying the receiver's own id
  kKinds
};
constexpr std::array<const char*, kKinds> kNames = {"valid",        "valid_late", "random_bytes", "forged_header",
                                                    "random_mac",   "replay_copy", "reused_number", "truncated",
                                                    "bit_flip",     "wrong_role",  "own_id"};
// Relative weights of the kinds.
constexpr std::array<int, kKinds> kWeights = {34, 5, 8, 8, 8, 8, 6, 7, 8, 4, 4};

struct Sent {
  Bytes bytes;
  std::uint8_t sender = 0;
  std::uint64_t sequence = 0;
};

TEST(LinkAdversary, NoInvalidDatagramIsAcceptedAndEveryValidOneIs) {
  expect_crypto_ready();
  constexpr int kDatagrams = 100'000;
  std::mt19937_64 rng(0x5EC0'18);
  const auto uniform = [&](std::uint64_t n) { return std::uniform_int_distribution<std::uint64_t>(0, n - 1)(rng); };

  const FleetKey key(test_key_bytes());
  std::array<std::uint8_t, kKeyBytes> attacker_bytes{};
  for (auto& b : attacker_bytes) b = static_cast<std::uint8_t>(uniform(256));
  const FleetKey attacker_key(attacker_bytes.data());

  // The receiver is vessel 1 of a four-vessel fleet led by vessel 0.
  ReceiverConfig config;
  config.own_id = 1;
  config.leader_id = 0;
  config.fleet_id = 7;
  config.vessel_count = 4;
  config.max_age_s = 1.0;
  config.max_future_s = 0.25;
  LinkReceiver rx(key, config);

  std::array<LinkSender, 4> senders = {LinkSender(key, {7, 0}, 1'000), LinkSender(key, {7, 1}, 2'000),
                                       LinkSender(key, {7, 2}, 3'000), LinkSender(key, {7, 3}, 4'000)};
  std::array<LinkSender, 4> attackers = {LinkSender(attacker_key, {7, 0}, 1), LinkSender(attacker_key, {7, 1}, 1),
                                         LinkSender(attacker_key, {7, 2}, 1), LinkSender(attacker_key, {7, 3}, 1)};

  std::int64_t now = kNowNs;
  const auto message_time = [&] { return now - static_cast<std::int64_t>(uniform(50)) * kMsNs; };  // 0..49 ms latency
  LeaderTrajectory trajectory = sample_trajectory();
  StateBeacon beacon = sample_beacon();

  // A signed datagram of vessel `id` (a trajectory when asked, else a beacon), varying content.
  const auto make = [&](LinkSender& s, bool as_trajectory) {
    Sent out;
    out.bytes.resize(kMaxDatagramBytes);
    std::size_t n = 0;
    out.sender = s.config().own_id;
    out.sequence = s.next_sequence();
    EncodeStatus st;
    if (as_trajectory) {
      trajectory.count = static_cast<int>(uniform(kTrajectoryMaxPoints + 1));
      trajectory.time_s += 0.1;
      st = s.build(trajectory, message_time(), out.bytes.data(), out.bytes.size(), n);
    } else {
      beacon.count = static_cast<int>(uniform(kBeaconMaxPoints + 1));
      beacon.x_m += 0.01;
      st = s.build(beacon, message_time(), out.bytes.data(), out.bytes.size(), n);
    }
    EXPECT_EQ(st, EncodeStatus::kOk);
    out.bytes.resize(n);
    return out;
  };
  // A valid datagram: the leader (trajectory or beacon) or follower 2 or 3 (beacon).
  const auto make_valid = [&] {
    const std::uint8_t id = std::array<std::uint8_t, 3>{0, 2, 3}[uniform(3)];
    return make(senders[id], id == 0 && uniform(2) == 0);
  };

  std::deque<Sent> accepted_history;                     // the last 512 accepted datagrams
  std::deque<std::pair<int, Sent>> late;                 // (due call, datagram) held back
  std::array<std::uint64_t, kKinds> offered{};
  std::array<std::array<std::uint64_t, kReceiveStatusCount>, kKinds> outcome{};
  std::uint64_t valid_offered = 0, wrong = 0;
  std::string first_wrong;
  Received out;
  int calls = 0;

  // Offers one datagram; `valid` says whether it must be accepted (and then with these header fields).
  const auto offer = [&](Kind kind, const Bytes& d, bool valid, const Sent* expect) {
    const ReceiveStatus s = rx.accept(d.data(), d.size(), now, out);
    ++calls;
    ++offered[kind];
    ++outcome[kind][static_cast<std::size_t>(s)];
    bool right = valid ? s == ReceiveStatus::kAccepted : s != ReceiveStatus::kAccepted;
    if (valid && right && expect != nullptr) {
      right = out.header.sender_id == expect->sender && out.header.sequence == expect->sequence;
    }
    if (valid) ++valid_offered;
    if (!right) {
      if (wrong == 0) first_wrong = std::string(kNames[kind]) + " at call " + std::to_string(calls) + ": " + to_string(s);
      ++wrong;
    }
    if (s == ReceiveStatus::kAccepted && right && expect != nullptr) {
      accepted_history.push_back(*expect);
      if (accepted_history.size() > 512) accepted_history.pop_front();
    }
    now += kMsNs;
  };
  // After a corrupted copy, the original is still good: delivered half of the time.
  const auto maybe_original = [&](const Sent& original) {
    if (uniform(2) == 0 && calls < kDatagrams) offer(kValid, original.bytes, true, &original);
  };

  int total_weight = 0;
  for (int w : kWeights) total_weight += w;
  while (calls < kDatagrams) {
    if (!late.empty() && late.front().first <= calls) {
      const Sent s = late.front().second;
      late.pop_front();
      offer(kValidLate, s.bytes, true, &s);
      continue;
    }
    int pick = static_cast<int>(uniform(static_cast<std::uint64_t>(total_weight)));
    int kind = 0;
    while (pick >= kWeights[static_cast<std::size_t>(kind)]) pick -= kWeights[static_cast<std::size_t>(kind++)];
    switch (kind) {
      case kValid: {
        const Sent s = make_valid();
        offer(kValid, s.bytes, true, &s);
        break;
      }
      case kValidLate:
        late.emplace_back(calls + 1 + static_cast<int>(uniform(20)), make_valid());
        break;
      case kRandomBytes: {
        Bytes d(uniform(601));
        for (auto& b : d) b = static_cast<std::uint8_t>(uniform(256));
        if (!d.empty() && uniform(2) == 0) {  // half of them with the right magic and version
          d[0] = kMagic0;
          if (d.size() > 1) d[1] = kMagic1;
          if (d.size() > 2) d[2] = kVersion;
        }
        offer(kRandomBytes, d, false, nullptr);
        break;
      }
      case kForgedHeader: {
        const std::uint8_t id = static_cast<std::uint8_t>(uniform(4));
        offer(kForgedHeader, make(attackers[id], uniform(2) == 0).bytes, false, nullptr);
        break;
      }
      case kRandomMac: {
        const Sent s = make_valid();
        Bytes d = s.bytes;
        for (std::size_t i = d.size() - kTagBytes; i < d.size(); ++i) d[i] = static_cast<std::uint8_t>(uniform(256));
        offer(kRandomMac, d, false, nullptr);
        maybe_original(s);
        break;
      }
      case kReplayCopy:
        if (accepted_history.empty()) break;
        offer(kReplayCopy, accepted_history[uniform(accepted_history.size())].bytes, false, nullptr);
        break;
      case kReusedNumber: {
        if (accepted_history.empty()) break;
        const Sent& old = accepted_history[uniform(accepted_history.size())];
        LinkSender restarted(key, {7, old.sender}, old.sequence);
        offer(kReusedNumber, make(restarted, old.sender == 0 && uniform(2) == 0).bytes, false, nullptr);
        break;
      }
      case kTruncated: {
        const Sent s = make_valid();
        const Bytes d(s.bytes.begin(), s.bytes.begin() + static_cast<std::ptrdiff_t>(uniform(s.bytes.size())));
        offer(kTruncated, d, false, nullptr);
        maybe_original(s);
        break;
      }
      case kBitFlip: {
        const Sent s = make_valid();
        Bytes d = s.bytes;
        const std::uint64_t bit = uniform(d.size() * 8);
        d[bit / 8] = static_cast<std::uint8_t>(d[bit / 8] ^ (1u << (bit % 8)));
        offer(kBitFlip, d, false, nullptr);
        maybe_original(s);
        break;
      }
      case kWrongRole:
        offer(kWrongRole, make(senders[2 + uniform(2)], true).bytes, false, nullptr);
        break;
      case kOwnIdFromAir:
        offer(kOwnIdFromAir, make(senders[1], uniform(2) == 0).bytes, false, nullptr);
        break;
      default:
        break;
    }
  }

  EXPECT_EQ(wrong, 0u) << "first: " << first_wrong;
  EXPECT_EQ(calls, kDatagrams);
  EXPECT_EQ(rx.counters().total(), static_cast<std::uint64_t>(kDatagrams));
  EXPECT_EQ(rx.counters().accepted, valid_offered);
  for (int k = 0; k < kKinds; ++k) {
    EXPECT_GT(offered[static_cast<std::size_t>(k)], 2000u) << kNames[static_cast<std::size_t>(k)] << " rarely offered";
    std::string line = std::string(kNames[static_cast<std::size_t>(k)]) + ": " +
                       std::to_string(offered[static_cast<std::size_t>(k)]);
    for (std::size_t s = 0; s < kReceiveStatusCount; ++s) {
      if (outcome[static_cast<std::size_t>(k)][s] != 0) {
        line += std::string(" ") + to_string(static_cast<ReceiveStatus>(s)) + " " +
                std::to_string(outcome[static_cast<std::size_t>(k)][s]);
      }
    }
    std::printf("%s\n", line.c_str());
  }
  // The refusals land where the design says they must.
  const auto only = [&](Kind k, ReceiveStatus s) {
    EXPECT_EQ(outcome[k][static_cast<std::size_t>(s)], offered[k]) << kNames[k] << " not all " << to_string(s);
  };
  only(kForgedHeader, ReceiveStatus::kBadMac);
  only(kRandomMac, ReceiveStatus::kBadMac);
  only(kReplayCopy, ReceiveStatus::kReplayed);
  only(kReusedNumber, ReceiveStatus::kReplayed);
  only(kTruncated, ReceiveStatus::kMalformed);
  only(kWrongRole, ReceiveStatus::kWrongRole);
  only(kOwnIdFromAir, ReceiveStatus::kOwnId);
  EXPECT_EQ(outcome[kBitFlip][static_cast<std::size_t>(ReceiveStatus::kMalformed)] +
                outcome[kBitFlip][static_cast<std::size_t>(ReceiveStatus::kBadMac)],
            offered[kBitFlip]);
  EXPECT_GT(outcome[kBitFlip][static_cast<std::size_t>(ReceiveStatus::kBadMac)], 0u);
  EXPECT_GT(outcome[kRandomBytes][static_cast<std::size_t>(ReceiveStatus::kMalformed)], 0u);
}

}  // namespace adversary_tests
}  // namespace usv::link::test
