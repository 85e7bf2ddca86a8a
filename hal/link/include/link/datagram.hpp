#pragma once
/// The datagram layout of the fleet link (docs/link.md, "Datagrams") without the cryptography:
/// a 26-byte versioned header, the payload of one message, a 16-byte authentication tag.
/// Little-endian, fixed offsets. Pure functions: no I/O, no heap, no exceptions; every failure
/// is a status. The sender (link_sender.hpp) and the receiver (link_receiver.hpp) add the tag.
#include <cstddef>
#include <cstdint>

#include "link/messages.hpp"

namespace usv::link {

/// Largest datagram the transport carries. Must equal hal::kMaxDatagramBytes
/// (hal/core/include/hal/fleet_link.hpp): the integration adds
/// static_assert(link::kMaxDatagramBytes == hal::kMaxDatagramBytes).
inline constexpr std::size_t kMaxDatagramBytes = 512;

inline constexpr std::uint8_t kMagic0 = 0x55;  ///< 'U'
inline constexpr std::uint8_t kMagic1 = 0x4C;  ///< 'L'
inline constexpr std::uint8_t kVersion = 1;
inline constexpr std::size_t kHeaderBytes = 26;
/// HMAC-SHA-512-256 truncated to its first 16 bytes (docs/link.md, "Authentication").
inline constexpr std::size_t kTagBytes = 16;

/// The message a datagram carries; values pinned.
enum class MessageType : std::uint8_t {
  kLeaderTrajectory = 1,
  kStateBeacon = 2,
};

/// Payload bytes of a trajectory of `count` points: 10 + 22 per point (252 for 11).
constexpr std::size_t trajectory_payload_bytes(int count) { return 10u + 22u * static_cast<std::size_t>(count); }
/// Payload bytes of a beacon of `count` predicted points: 18 + 8 per point (186 for 21).
constexpr std::size_t beacon_payload_bytes(int count) { return 18u + 8u * static_cast<std::size_t>(count); }
/// Whole datagram: header, payload, tag.
constexpr std::size_t datagram_bytes(std::size_t payload_bytes) { return kHeaderBytes + payload_bytes + kTagBytes; }

inline constexpr std::size_t kMaxTrajectoryDatagramBytes = datagram_bytes(trajectory_payload_bytes(kTrajectoryMaxPoints));
inline constexpr std::size_t kMaxBeaconDatagramBytes = datagram_bytes(beacon_payload_bytes(kBeaconMaxPoints));
static_assert(kMaxTrajectoryDatagramBytes == 294 && kMaxTrajectoryDatagramBytes <= kMaxDatagramBytes);
static_assert(kMaxBeaconDatagramBytes == 228 && kMaxBeaconDatagramBytes <= kMaxDatagramBytes);

/// The header's fields (the magic, version and reserved byte are implied).
struct DatagramHeader {
  MessageType type = MessageType::kStateBeacon;
  std::uint16_t fleet_id = 0;
  std::uint8_t sender_id = 0;      ///< 0..8 (kMaxVessels - 1)
  std::uint64_t sequence = 0;      ///< per sender, strictly increasing, never reused within a key's life
  std::int64_t send_time_ns = 0;   ///< sender's GNSS-referenced time, ns since the Unix epoch (UTC)
  std::uint16_t payload_bytes = 0; ///< bytes between the header and the tag
};

/// Why a datagram does not parse. The receiver reports all of them as kMalformed.
enum class DecodeStatus : std::uint8_t {
  kOk = 0,
  kShort = 1,       ///< fewer bytes than a header and a tag, or a payload shorter than its fixed part
  kBadMagic = 2,
  kBadVersion = 3,
  kBadType = 4,     ///< not a MessageType
  kBadLength = 5,   ///< longer than kMaxDatagramBytes, or the lengths (datagram, payload, count) disagree
  kBadField = 6,    ///< reserved byte not 0, count over its maximum, a value outside its domain
};

/// Why a message cannot be encoded; nothing is written then.
enum class EncodeStatus : std::uint8_t {
  kOk = 0,
  kOutOfRange = 1,         ///< a value not representable in its field (never clamped), a count or stride outside its range
  kNotFinite = 2,          ///< NaN or infinity
  kBufferTooSmall = 3,     ///< capacity below the datagram's size
  kBadConfig = 4,          ///< sender id > 8
  kSequenceExhausted = 5,  ///< the sender has used its last sequence number: a new key is needed
};

/// Lower-case names ("ok", "bad_magic", ...); never null.
const char* to_string(DecodeStatus status);
const char* to_string(EncodeStatus status);

/// Writes the kHeaderBytes header to out[0, kHeaderBytes). Sender ids are not checked here.
void write_header(const DatagramHeader& header, std::uint8_t* out);

/// The format checks made before authentication: size, magic, version, type, reserved byte and
/// the lengths (datagram = header + payload + tag, payload = its count's length, count within its
/// maximum). The sender id is not judged here (the receiver knows the fleet). Reads data[0,
/// length) only; `out` is written only on kOk.
DecodeStatus parse_header(const std::uint8_t* data, std::size_t length, DatagramHeader& out);

/// Payload encoders: out must hold `capacity` bytes; `length` is set and `out` written only on kOk.
EncodeStatus encode_payload(const LeaderTrajectory& msg, std::uint8_t* out, std::size_t capacity, std::size_t& length);
EncodeStatus encode_payload(const StateBeacon& msg, std::uint8_t* out, std::size_t capacity, std::size_t& length);

/// Payload decoders (the bytes between header and tag); `out` is written only on kOk.
/// kShort / kBadLength when the length is not the one its count needs, kBadField for a value
/// outside its domain (count, stride, heading raw >= 2 pi, mode, non-finite time).
DecodeStatus decode_payload(const std::uint8_t* payload, std::size_t length, LeaderTrajectory& out);
DecodeStatus decode_payload(const std::uint8_t* payload, std::size_t length, StateBeacon& out);

}  // namespace usv::link
