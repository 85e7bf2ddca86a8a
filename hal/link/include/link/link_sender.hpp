#pragma once
/// The sending end of the fleet link: builds and signs datagrams with the sender's own strictly
/// increasing sequence number (docs/link.md, "Sequence numbers"). No heap, no exceptions.
#include <cstddef>
#include <cstdint>

#include "link/datagram.hpp"
#include "link/fleet_key.hpp"
#include "link/messages.hpp"

namespace usv::link {

struct SenderConfig {
  std::uint16_t fleet_id = 0;
  std::uint8_t own_id = 0;  ///< this vessel, 0..kMaxVessels - 1 (else every build is kBadConfig)
};

/// A first sequence number for a sender that keeps no record of its last one: its GNSS time in
/// microseconds since the Unix epoch (0 for a time before it). A sender restarted with the same
/// key then continues above every number it used before, provided it sent fewer than one
/// datagram per microsecond on average and its clock was GNSS time both times.
std::uint64_t sequence_start_from_gnss(std::int64_t now_gnss_ns);

class LinkSender {
 public:
  /// `key` must outlive the sender. The first datagram carries `first_sequence`.
  LinkSender(const FleetKey& key, const SenderConfig& config, std::uint64_t first_sequence);

  /// Writes one signed datagram (header, payload, tag) of `msg` sent at `now_gnss_ns` into
  /// out[0, length). On kOk the sequence number is used up; on any other status nothing is
  /// written and the sequence number stays. `capacity`: kMaxDatagramBytes is always enough.
  EncodeStatus build(const LeaderTrajectory& msg, std::int64_t now_gnss_ns, std::uint8_t* out, std::size_t capacity,
                     std::size_t& length);
  EncodeStatus build(const StateBeacon& msg, std::int64_t now_gnss_ns, std::uint8_t* out, std::size_t capacity,
                     std::size_t& length);

  /// The sequence number of the next datagram.
  std::uint64_t next_sequence() const { return next_sequence_; }
  /// True once UINT64_MAX was used: every further build is kSequenceExhausted (a new key is due).
  bool exhausted() const { return exhausted_; }
  const SenderConfig& config() const { return config_; }

 private:
  template <typename Msg>
  EncodeStatus build_message(MessageType type, const Msg& msg, std::int64_t now_gnss_ns, std::uint8_t* out,
                             std::size_t capacity, std::size_t& length);

  const FleetKey& key_;
  SenderConfig config_;
  std::uint64_t next_sequence_;
  bool exhausted_ = false;
};

}  // namespace usv::link
