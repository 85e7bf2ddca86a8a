// LinkReceiver: format, tag, sender, own id, role, fields, replay window, age - in that order.
#include "link/link_receiver.hpp"

#include <cmath>

namespace usv::link {
namespace {

// now - send > limit, without overflow for any int64 values (limit >= 0).
bool older_than(std::int64_t send_ns, std::int64_t now_ns, std::int64_t limit_ns) {
  if (send_ns >= now_ns) return false;
  return static_cast<std::uint64_t>(now_ns) - static_cast<std::uint64_t>(send_ns) > static_cast<std::uint64_t>(limit_ns);
}

// send - now > limit, without overflow (limit >= 0).
bool later_than(std::int64_t send_ns, std::int64_t now_ns, std::int64_t limit_ns) {
  if (send_ns <= now_ns) return false;
  return static_cast<std::uint64_t>(send_ns) - static_cast<std::uint64_t>(now_ns) > static_cast<std::uint64_t>(limit_ns);
}

std::int64_t seconds_to_ns(double s) { return std::isfinite(s) && s >= 0.0 && s <= 3600.0 ? std::llround(s * 1e9) : 0; }

}  // namespace

const char* to_string(ReceiveStatus status) {
  switch (status) {
    case ReceiveStatus::kAccepted: return "accepted";
    case ReceiveStatus::kMalformed: return "malformed";
    case ReceiveStatus::kBadMac: return "bad_mac";
    case ReceiveStatus::kUnknownSender: return "unknown_sender";
    case ReceiveStatus::kOwnId: return "own_id";
    case ReceiveStatus::kWrongRole: return "wrong_role";
    case ReceiveStatus::kReplayed: return "replayed";
    case ReceiveStatus::kTooOld: return "too_old";
    case ReceiveStatus::kFromTheFuture: return "from_the_future";
  }
  return "unknown";
}

bool receiver_config_valid(const ReceiverConfig& c) {
  return c.vessel_count >= 1 && c.vessel_count <= kMaxVessels && c.own_id < c.vessel_count &&
         c.leader_id < c.vessel_count && std::isfinite(c.max_age_s) && c.max_age_s > 0.0 && c.max_age_s <= 3600.0 &&
         std::isfinite(c.max_future_s) && c.max_future_s >= 0.0 && c.max_future_s <= 60.0;
}

std::uint64_t ReceiverCounters::of(ReceiveStatus status) const {
  switch (status) {
    case ReceiveStatus::kAccepted: return accepted;
    case ReceiveStatus::kMalformed: return malformed;
    case ReceiveStatus::kBadMac: return bad_mac;
    case ReceiveStatus::kUnknownSender: return unknown_sender;
    case ReceiveStatus::kOwnId: return own_id;
    case ReceiveStatus::kWrongRole: return wrong_role;
    case ReceiveStatus::kReplayed: return replayed;
    case ReceiveStatus::kTooOld: return too_old;
    case ReceiveStatus::kFromTheFuture: return from_the_future;
  }
  return 0;
}

std::uint64_t ReceiverCounters::total() const {
  return accepted + malformed + bad_mac + unknown_sender + own_id + wrong_role + replayed + too_old + from_the_future;
}

LinkReceiver::LinkReceiver(const FleetKey& key, const ReceiverConfig& config)
    : key_(key),
      config_(config),
      vessel_count_(receiver_config_valid(config) ? config.vessel_count : 0),
      max_age_ns_(seconds_to_ns(config.max_age_s)),
      max_future_ns_(seconds_to_ns(config.max_future_s)) {}

ReceiveStatus LinkReceiver::accept(const std::uint8_t* data, std::size_t length, std::int64_t now_gnss_ns,
                                   Received& out) {
  const ReceiveStatus s = judge(data, length, now_gnss_ns, out);
  switch (s) {
    case ReceiveStatus::kAccepted: ++counters_.accepted; break;
    case ReceiveStatus::kMalformed: ++counters_.malformed; break;
    case ReceiveStatus::kBadMac: ++counters_.bad_mac; break;
    case ReceiveStatus::kUnknownSender: ++counters_.unknown_sender; break;
    case ReceiveStatus::kOwnId: ++counters_.own_id; break;
    case ReceiveStatus::kWrongRole: ++counters_.wrong_role; break;
    case ReceiveStatus::kReplayed: ++counters_.replayed; break;
    case ReceiveStatus::kTooOld: ++counters_.too_old; break;
    case ReceiveStatus::kFromTheFuture: ++counters_.from_the_future; break;
  }
  return s;
}

ReceiveStatus LinkReceiver::judge(const std::uint8_t* data, std::size_t length, std::int64_t now_gnss_ns,
                                  Received& out) {
  // 1. Format: sizes, magic, version, type, lengths. Reads nothing beyond `length`.
  DatagramHeader header;
  if (parse_header(data, length, header) != DecodeStatus::kOk) return ReceiveStatus::kMalformed;
  // 2. The tag over header and payload: nothing below trusts a field before this.
  const std::size_t signed_bytes = length - kTagBytes;
  if (!tag_matches(key_, data, signed_bytes, data + signed_bytes)) return ReceiveStatus::kBadMac;
  // 3. Who sent it, and whether it may send this.
  if (header.fleet_id != config_.fleet_id || header.sender_id >= vessel_count_) return ReceiveStatus::kUnknownSender;
  if (header.sender_id == config_.own_id) return ReceiveStatus::kOwnId;
  if (header.type == MessageType::kLeaderTrajectory && header.sender_id != config_.leader_id) {
    return ReceiveStatus::kWrongRole;
  }
  // 4. The payload's fields, into a local copy (out stays as it was on any refusal).
  const std::uint8_t* payload = data + kHeaderBytes;
  LeaderTrajectory trajectory;
  StateBeacon beacon;
  const DecodeStatus d = header.type == MessageType::kLeaderTrajectory
                             ? decode_payload(payload, header.payload_bytes, trajectory)
                             : decode_payload(payload, header.payload_bytes, beacon);
  if (d != DecodeStatus::kOk) return ReceiveStatus::kMalformed;
  // 5. Replay window (read only), then freshness.
  ReplayWindow& sender_window = windows_[header.sender_id];
  if (sender_window.check(header.sequence) != ReplayWindow::Verdict::kFresh) return ReceiveStatus::kReplayed;
  if (older_than(header.send_time_ns, now_gnss_ns, max_age_ns_)) return ReceiveStatus::kTooOld;
  if (later_than(header.send_time_ns, now_gnss_ns, max_future_ns_)) return ReceiveStatus::kFromTheFuture;
  // 6. Accepted: only now does the window move.
  sender_window.accept(header.sequence);
  out.header = header;
  if (header.type == MessageType::kLeaderTrajectory) {
    out.trajectory = trajectory;
  } else {
    out.beacon = beacon;
  }
  return ReceiveStatus::kAccepted;
}

}  // namespace usv::link
