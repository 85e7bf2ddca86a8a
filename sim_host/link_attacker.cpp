#include "link_attacker.hpp"

#include "fleet_link_client.hpp"
#include "link/datagram.hpp"

namespace usv::sim {

namespace {

/// The attacker's own key: anything but the fleet's.
std::array<std::uint8_t, link::kKeyBytes> attacker_key_bytes() {
  std::array<std::uint8_t, link::kKeyBytes> b{};
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = static_cast<std::uint8_t>(0x3Cu + 7u * i);
  return b;
}

/// Sequence numbers far above any the vessels use: a forged datagram is never refused as old.
constexpr std::uint64_t kForgedSequence = 1ull << 62;

}  // namespace

LinkAttacker::LinkAttacker(hal::FleetLink& air, const link::FleetKey& fleet_key, std::uint16_t fleet_id, int vessels)
    : air_(air),
      own_key_(attacker_key_bytes().data()),
      as_leader_(own_key_, link::SenderConfig{fleet_id, 0}, kForgedSequence),
      as_follower_(fleet_key, link::SenderConfig{fleet_id, 1}, kForgedSequence),
      vessels_(vessels),
      ring_(kRecorded) {}

void LinkAttacker::listen() {
  // Bounded: the air's receive queue holds at most MemoryLinkNetwork::kQueueDatagrams.
  for (int n = 0; n < 256 && air_.receive(rx_) == hal::LinkStatus::kOk; ++n) {
    ++counters_.heard;
    link::DatagramHeader h;
    if (link::parse_header(rx_.data.data(), rx_.length, h) != link::DecodeStatus::kOk) continue;
    if (h.type != link::MessageType::kLeaderTrajectory || h.sender_id != 0) continue;
    Recorded& r = ring_[recorded_total_ % kRecorded];
    r.bytes = rx_.data;
    r.length = rx_.length;
    ++recorded_total_;
    ++counters_.recorded;
  }
}

const LinkAttacker::Recorded* LinkAttacker::recorded(std::size_t age) const {
  if (age >= recorded_total_ || age >= kRecorded) return nullptr;
  return &ring_[(recorded_total_ - 1 - age) % kRecorded];
}

void LinkAttacker::send(const std::uint8_t* data, std::size_t length, bool replayed) {
  if (air_.send(data, length) != hal::LinkStatus::kOk) {
    ++counters_.send_failures;
    return;
  }
  ++(replayed ? counters_.replayed_sent : counters_.forged_sent);
}

void LinkAttacker::forge(const ctl::LeaderBroadcast& displaced, std::int64_t now_gnss_ns) {
  const link::LeaderTrajectory t = fleet::to_link(displaced);
  std::size_t length = 0;
  // As the leader, with a key of its own: bad MAC.
  if (as_leader_.build(t, now_gnss_ns, tx_.data(), tx_.size(), length) == link::EncodeStatus::kOk) {
    send(tx_.data(), length, false);
  }
  // The insider: a follower's valid signature on a trajectory (wrong role).
  if (as_follower_.build(t, now_gnss_ns, tx_.data(), tx_.size(), length) == link::EncodeStatus::kOk) {
    send(tx_.data(), length, false);
  }
  if (const Recorded* r = recorded(0)) {
    // A recorded one with a bit of its payload flipped: bad MAC.
    tx_ = r->bytes;
    tx_[link::kHeaderBytes + 3] ^= 0x10u;
    send(tx_.data(), r->length, false);
    // Truncated: malformed.
    send(r->bytes.data(), r->length / 2, false);
    // From a sender outside the fleet.
    link::DatagramHeader h;
    if (link::parse_header(r->bytes.data(), r->length, h) == link::DecodeStatus::kOk) {
      tx_ = r->bytes;
      h.sender_id = static_cast<std::uint8_t>(vessels_ < link::kMaxVessels ? vessels_ : 0);
      link::write_header(h, tx_.data());
      send(tx_.data(), r->length, false);
    }
  }
}

void LinkAttacker::replay() {
  if (const Recorded* r = recorded(0)) send(r->bytes.data(), r->length, true);
  if (const Recorded* r = recorded(20)) send(r->bytes.data(), r->length, true);
}

}  // namespace usv::sim
