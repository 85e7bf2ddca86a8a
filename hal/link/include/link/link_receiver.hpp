#pragma once
/// The receiving end of the fleet link: authenticates, classifies and de-duplicates datagrams
/// (docs/link.md, "Receiver"). Fixed size, no heap, no exceptions, bounded time (one HMAC over at
/// most kMaxDatagramBytes, fixed loops); every outcome a status and a counter.
#include <array>
#include <cstddef>
#include <cstdint>

#include "link/datagram.hpp"
#include "link/fleet_key.hpp"
#include "link/messages.hpp"
#include "link/replay_window.hpp"

namespace usv::link {

/// What accept() made of a datagram; values pinned (telemetry and the HIL summary report them).
/// The checks run in this order (docs/link.md): format, tag, sender, own id, role, payload
/// fields, replay window, age. Nothing of a datagram is believed before its tag matched.
enum class ReceiveStatus : std::uint8_t {
  kAccepted = 0,
  kMalformed = 1,       ///< short, oversize, bad magic / version / type / lengths, reserved byte, a bad field
  kBadMac = 2,          ///< the tag does not match (forged, corrupted, or another key)
  kUnknownSender = 3,   ///< authenticated, but sender id >= the fleet's vessel count, or another fleet id
  kOwnId = 4,           ///< authenticated, but carries this vessel's own id (a reflection)
  kWrongRole = 5,       ///< authenticated leader trajectory from a vessel that is not the configured leader
  kReplayed = 6,        ///< authenticated, but its sequence number was accepted before or is below the window
  kTooOld = 7,          ///< authenticated, but sent more than max_age_s before now
  kFromTheFuture = 8,   ///< authenticated, but sent more than max_future_s after now
};
inline constexpr std::size_t kReceiveStatusCount = 9;

/// Lower-case name ("accepted", "bad_mac", ...); never null.
const char* to_string(ReceiveStatus status);

/// Configuration of one vessel's receiver.
struct ReceiverConfig {
  std::uint8_t own_id = 1;        ///< this vessel, < vessel_count
  std::uint8_t leader_id = 0;     ///< the only sender whose trajectories are accepted, < vessel_count
  std::uint16_t fleet_id = 0;     ///< datagrams of another fleet id are kUnknownSender
  std::uint8_t vessel_count = 3;  ///< ids 0 .. vessel_count - 1 are the fleet; 1..kMaxVessels
  double max_age_s = 1.0;         ///< oldest send time accepted: now - max_age_s; (0, 3600]
  double max_future_s = 0.25;     ///< clock disagreement tolerated: send time <= now + max_future_s; [0, 60]
};

/// True when every field of `config` is within its documented range.
bool receiver_config_valid(const ReceiverConfig& config);

/// Counters of every outcome since construction; they only grow.
struct ReceiverCounters {
  std::uint64_t accepted = 0;
  std::uint64_t malformed = 0;
  std::uint64_t bad_mac = 0;
  std::uint64_t unknown_sender = 0;
  std::uint64_t own_id = 0;
  std::uint64_t wrong_role = 0;
  std::uint64_t replayed = 0;
  std::uint64_t too_old = 0;
  std::uint64_t from_the_future = 0;

  /// The counter of `status`.
  std::uint64_t of(ReceiveStatus status) const;
  /// Sum of all counters: the datagrams given to accept().
  std::uint64_t total() const;
};

/// An accepted datagram: its header and the message its type names (the other is left as it was).
struct Received {
  DatagramHeader header;
  LeaderTrajectory trajectory;  ///< when header.type == kLeaderTrajectory
  StateBeacon beacon;           ///< when header.type == kStateBeacon
};

class LinkReceiver {
 public:
  /// `key` must outlive the receiver. An invalid `config` (receiver_config_valid false) is a
  /// programmer error; the receiver then fails closed: every authenticated datagram is
  /// kUnknownSender.
  LinkReceiver(const FleetKey& key, const ReceiverConfig& config);

  /// Judges the datagram data[0, length) received at `now_gnss_ns` (this vessel's
  /// GNSS-referenced time, ns since the Unix epoch). On kAccepted `out` is written and the
  /// sender's replay window records the sequence number; on any other status neither changes.
  /// Exactly one counter grows per call. No heap, no exceptions, no system calls.
  ReceiveStatus accept(const std::uint8_t* data, std::size_t length, std::int64_t now_gnss_ns, Received& out);

  const ReceiverCounters& counters() const { return counters_; }
  const ReceiverConfig& config() const { return config_; }
  /// The replay window of vessel `sender_id` (< kMaxVessels).
  const ReplayWindow& window(std::uint8_t sender_id) const { return windows_[sender_id]; }

 private:
  ReceiveStatus judge(const std::uint8_t* data, std::size_t length, std::int64_t now_gnss_ns, Received& out);

  const FleetKey& key_;
  ReceiverConfig config_;
  std::uint8_t vessel_count_;  ///< 0 when config_ is invalid (fail closed)
  std::int64_t max_age_ns_;
  std::int64_t max_future_ns_;
  std::array<ReplayWindow, kMaxVessels> windows_{};
  ReceiverCounters counters_{};
};

}  // namespace usv::link
