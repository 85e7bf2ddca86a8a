// LinkSender: header + payload + truncated HMAC-SHA-512-256, one sequence number per datagram.
#include "link/link_sender.hpp"

#include <array>
#include <cstdint>

namespace usv::link {

std::uint64_t sequence_start_from_gnss(std::int64_t now_gnss_ns) {
  return now_gnss_ns <= 0 ? 0 : static_cast<std::uint64_t>(now_gnss_ns / 1000);
}

LinkSender::LinkSender(const FleetKey& key, const SenderConfig& config, std::uint64_t first_sequence)
    : key_(key), config_(config), next_sequence_(first_sequence) {}

EncodeStatus LinkSender::build(const LeaderTrajectory& msg, std::int64_t now_gnss_ns, std::uint8_t* out,
                               std::size_t capacity, std::size_t& length) {
  return build_message(MessageType::kLeaderTrajectory, msg, now_gnss_ns, out, capacity, length);
}

EncodeStatus LinkSender::build(const StateBeacon& msg, std::int64_t now_gnss_ns, std::uint8_t* out,
                               std::size_t capacity, std::size_t& length) {
  return build_message(MessageType::kStateBeacon, msg, now_gnss_ns, out, capacity, length);
}

template <typename Msg>
EncodeStatus LinkSender::build_message(MessageType type, const Msg& msg, std::int64_t now_gnss_ns,
                                       std::uint8_t* out, std::size_t capacity, std::size_t& length) {
  if (config_.own_id >= kMaxVessels) return EncodeStatus::kBadConfig;
  if (exhausted_) return EncodeStatus::kSequenceExhausted;
  std::array<std::uint8_t, kMaxDatagramBytes> buffer{};
  std::uint8_t* datagram = buffer.data();
  std::size_t payload_bytes = 0;
  const EncodeStatus s =
      encode_payload(msg, datagram + kHeaderBytes, kMaxDatagramBytes - kHeaderBytes - kTagBytes, payload_bytes);
  if (s != EncodeStatus::kOk) return s;
  const std::size_t total = datagram_bytes(payload_bytes);
  if (out == nullptr || capacity < total) return EncodeStatus::kBufferTooSmall;
  DatagramHeader header;
  header.type = type;
  header.fleet_id = config_.fleet_id;
  header.sender_id = config_.own_id;
  header.sequence = next_sequence_;
  header.send_time_ns = now_gnss_ns;
  header.payload_bytes = static_cast<std::uint16_t>(payload_bytes);
  write_header(header, datagram);
  compute_tag(key_, datagram, kHeaderBytes + payload_bytes, datagram + kHeaderBytes + payload_bytes);
  for (std::size_t i = 0; i < total; ++i) out[i] = datagram[i];
  length = total;
  if (next_sequence_ == UINT64_MAX) {
    exhausted_ = true;
  } else {
    ++next_sequence_;
  }
  return EncodeStatus::kOk;
}

}  // namespace usv::link
