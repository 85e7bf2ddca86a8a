// The datagram header and the two payloads (layouts in docs/link.md, "Datagrams").
#include "link/datagram.hpp"

#include <array>
#include <bit>
#include <cmath>

#include "byte_io.hpp"

namespace usv::link {
namespace {

using namespace detail;

// Header offsets.
constexpr std::size_t kOffMagic = 0, kOffVersion = 2, kOffType = 3, kOffFleet = 4, kOffSender = 6, kOffReserved = 7,
                      kOffSequence = 8, kOffSendTime = 16, kOffPayloadBytes = 24;
// Trajectory payload offsets; a point is 22 bytes from kTrajPoints + 22 i.
constexpr std::size_t kTrajTime = 0, kTrajStride = 8, kTrajCount = 9, kTrajPoints = 10, kTrajPointBytes = 22;
// Beacon payload offsets; a predicted point is 8 bytes from kBeaconPoints + 8 i.
constexpr std::size_t kBeaconX = 0, kBeaconY = 4, kBeaconVx = 8, kBeaconVy = 10, kBeaconHeading = 12,
                      kBeaconMode = 14, kBeaconCount = 15, kBeaconStride = 16, kBeaconPoints = 18,
                      kBeaconPointBytes = 8;
static_assert(kTrajPoints == trajectory_payload_bytes(0) && kTrajPointBytes == trajectory_payload_bytes(1) - kTrajPoints);
static_assert(kBeaconPoints == beacon_payload_bytes(0) && kBeaconPointBytes == beacon_payload_bytes(1) - kBeaconPoints);
static_assert(kOffPayloadBytes + 2 == kHeaderBytes);

// Payload length check shared by parse_header and the payload decoders.
DecodeStatus check_payload_length(const std::uint8_t* payload, std::size_t length, std::size_t fixed,
                                  std::size_t count_offset, int max_count, std::size_t (*bytes_of)(int)) {
  if (payload == nullptr || length < fixed) return DecodeStatus::kShort;
  const int count = payload[count_offset];
  if (count > max_count) return DecodeStatus::kBadField;
  if (length != bytes_of(count)) return DecodeStatus::kBadLength;
  return DecodeStatus::kOk;
}
std::size_t traj_bytes(int count) { return trajectory_payload_bytes(count); }
std::size_t beacon_bytes(int count) { return beacon_payload_bytes(count); }

DecodeStatus check_trajectory_length(const std::uint8_t* payload, std::size_t length) {
  return check_payload_length(payload, length, kTrajPoints, kTrajCount, kTrajectoryMaxPoints, traj_bytes);
}
DecodeStatus check_beacon_length(const std::uint8_t* payload, std::size_t length) {
  return check_payload_length(payload, length, kBeaconPoints, kBeaconCount, kBeaconMaxPoints, beacon_bytes);
}

void put_s32(std::uint8_t* p, std::int64_t raw) { put_u32(p, static_cast<std::uint32_t>(static_cast<std::int32_t>(raw))); }
void put_s16(std::uint8_t* p, std::int64_t raw) { put_u16(p, static_cast<std::uint16_t>(static_cast<std::int16_t>(raw))); }

}  // namespace

const char* to_string(DecodeStatus status) {
  switch (status) {
    case DecodeStatus::kOk: return "ok";
    case DecodeStatus::kShort: return "short";
    case DecodeStatus::kBadMagic: return "bad_magic";
    case DecodeStatus::kBadVersion: return "bad_version";
    case DecodeStatus::kBadType: return "bad_type";
    case DecodeStatus::kBadLength: return "bad_length";
    case DecodeStatus::kBadField: return "bad_field";
  }
  return "unknown";
}

const char* to_string(EncodeStatus status) {
  switch (status) {
    case EncodeStatus::kOk: return "ok";
    case EncodeStatus::kOutOfRange: return "out_of_range";
    case EncodeStatus::kNotFinite: return "not_finite";
    case EncodeStatus::kBufferTooSmall: return "buffer_too_small";
    case EncodeStatus::kBadConfig: return "bad_config";
    case EncodeStatus::kSequenceExhausted: return "sequence_exhausted";
  }
  return "unknown";
}

void write_header(const DatagramHeader& h, std::uint8_t* out) {
  out[kOffMagic] = kMagic0;
  out[kOffMagic + 1] = kMagic1;
  out[kOffVersion] = kVersion;
  out[kOffType] = static_cast<std::uint8_t>(h.type);
  put_u16(out + kOffFleet, h.fleet_id);
  out[kOffSender] = h.sender_id;
  out[kOffReserved] = 0;
  put_u64(out + kOffSequence, h.sequence);
  put_u64(out + kOffSendTime, static_cast<std::uint64_t>(h.send_time_ns));
  put_u16(out + kOffPayloadBytes, h.payload_bytes);
}

DecodeStatus parse_header(const std::uint8_t* data, std::size_t length, DatagramHeader& out) {
  if (data == nullptr || length < kHeaderBytes + kTagBytes) return DecodeStatus::kShort;
  if (length > kMaxDatagramBytes) return DecodeStatus::kBadLength;
  if (data[kOffMagic] != kMagic0 || data[kOffMagic + 1] != kMagic1) return DecodeStatus::kBadMagic;
  if (data[kOffVersion] != kVersion) return DecodeStatus::kBadVersion;
  const std::uint8_t type = data[kOffType];
  if (type != static_cast<std::uint8_t>(MessageType::kLeaderTrajectory) &&
      type != static_cast<std::uint8_t>(MessageType::kStateBeacon)) {
    return DecodeStatus::kBadType;
  }
  if (data[kOffReserved] != 0) return DecodeStatus::kBadField;
  const std::uint16_t payload_bytes = get_u16(data + kOffPayloadBytes);
  if (kHeaderBytes + std::size_t{payload_bytes} + kTagBytes != length) return DecodeStatus::kBadLength;
  const std::uint8_t* payload = data + kHeaderBytes;
  const DecodeStatus s = type == static_cast<std::uint8_t>(MessageType::kLeaderTrajectory)
                             ? check_trajectory_length(payload, payload_bytes)
                             : check_beacon_length(payload, payload_bytes);
  if (s != DecodeStatus::kOk) return s;
  DatagramHeader h;
  h.type = static_cast<MessageType>(type);
  h.fleet_id = get_u16(data + kOffFleet);
  h.sender_id = data[kOffSender];
  h.sequence = get_u64(data + kOffSequence);
  h.send_time_ns = static_cast<std::int64_t>(get_u64(data + kOffSendTime));
  h.payload_bytes = payload_bytes;
  out = h;
  return DecodeStatus::kOk;
}

EncodeStatus encode_payload(const LeaderTrajectory& msg, std::uint8_t* out, std::size_t capacity,
                            std::size_t& length) {
  if (msg.count < 0 || msg.count > kTrajectoryMaxPoints) return EncodeStatus::kOutOfRange;
  if (msg.stride_steps < 1 || msg.stride_steps > 255) return EncodeStatus::kOutOfRange;
  if (!std::isfinite(msg.time_s)) return EncodeStatus::kNotFinite;
  const std::size_t bytes = trajectory_payload_bytes(msg.count);
  if (out == nullptr || capacity < bytes) return EncodeStatus::kBufferTooSmall;
  std::array<std::uint8_t, trajectory_payload_bytes(kTrajectoryMaxPoints)> buffer{};
  std::uint8_t* data = buffer.data();
  Encoder e;
  put_u64(data + kTrajTime, std::bit_cast<std::uint64_t>(msg.time_s));
  data[kTrajStride] = static_cast<std::uint8_t>(msg.stride_steps);
  data[kTrajCount] = static_cast<std::uint8_t>(msg.count);
  for (int i = 0; i < msg.count; ++i) {
    const TrajectoryPoint& p = msg.points[static_cast<std::size_t>(i)];
    std::uint8_t* q = data + kTrajPoints + kTrajPointBytes * static_cast<std::size_t>(i);
    put_s32(q + 0, e.scaled(p.x_m, kS32Milli));
    put_s32(q + 4, e.scaled(p.y_m, kS32Milli));
    put_s16(q + 8, e.scaled(p.vx_mps, kS16Milli));
    put_s16(q + 10, e.scaled(p.vy_mps, kS16Milli));
    put_s16(q + 12, e.scaled(p.ax_mps2, kS16Milli));
    put_s16(q + 14, e.scaled(p.ay_mps2, kS16Milli));
    put_u16(q + 16, e.heading(p.heading_rad));
    put_s16(q + 18, e.scaled(p.heading_rate_radps, kS16FiveThousandth));
    put_s16(q + 20, e.scaled(p.heading_accel_radps2, kS16Milli));
  }
  if (e.status() != EncodeStatus::kOk) return e.status();
  for (std::size_t b = 0; b < bytes; ++b) out[b] = data[b];
  length = bytes;
  return EncodeStatus::kOk;
}

EncodeStatus encode_payload(const StateBeacon& msg, std::uint8_t* out, std::size_t capacity, std::size_t& length) {
  if (msg.count < 0 || msg.count > kBeaconMaxPoints) return EncodeStatus::kOutOfRange;
  if (static_cast<std::uint8_t>(msg.mode) >= kVesselModeCount) return EncodeStatus::kOutOfRange;
  const std::size_t bytes = beacon_payload_bytes(msg.count);
  if (out == nullptr || capacity < bytes) return EncodeStatus::kBufferTooSmall;
  std::array<std::uint8_t, beacon_payload_bytes(kBeaconMaxPoints)> buffer{};
  std::uint8_t* data = buffer.data();
  Encoder e;
  put_s32(data + kBeaconX, e.scaled(msg.x_m, kS32Milli));
  put_s32(data + kBeaconY, e.scaled(msg.y_m, kS32Milli));
  put_s16(data + kBeaconVx, e.scaled(msg.vx_mps, kS16Milli));
  put_s16(data + kBeaconVy, e.scaled(msg.vy_mps, kS16Milli));
  put_u16(data + kBeaconHeading, e.heading(msg.heading_rad));
  data[kBeaconMode] = static_cast<std::uint8_t>(msg.mode);
  data[kBeaconCount] = static_cast<std::uint8_t>(msg.count);
  put_u16(data + kBeaconStride, static_cast<std::uint16_t>(e.scaled(msg.stride_s, kU16Milli)));
  for (int i = 0; i < msg.count; ++i) {
    const PredictedPosition& p = msg.points[static_cast<std::size_t>(i)];
    std::uint8_t* q = data + kBeaconPoints + kBeaconPointBytes * static_cast<std::size_t>(i);
    put_s32(q + 0, e.scaled(p.x_m, kS32Milli));
    put_s32(q + 4, e.scaled(p.y_m, kS32Milli));
  }
  if (e.status() != EncodeStatus::kOk) return e.status();
  for (std::size_t b = 0; b < bytes; ++b) out[b] = data[b];
  length = bytes;
  return EncodeStatus::kOk;
}

DecodeStatus decode_payload(const std::uint8_t* payload, std::size_t length, LeaderTrajectory& out) {
  if (const DecodeStatus s = check_trajectory_length(payload, length); s != DecodeStatus::kOk) return s;
  LeaderTrajectory msg;
  msg.time_s = std::bit_cast<double>(get_u64(payload + kTrajTime));
  if (!std::isfinite(msg.time_s)) return DecodeStatus::kBadField;
  msg.stride_steps = payload[kTrajStride];
  if (msg.stride_steps < 1) return DecodeStatus::kBadField;
  msg.count = payload[kTrajCount];
  for (int i = 0; i < msg.count; ++i) {
    TrajectoryPoint& p = msg.points[static_cast<std::size_t>(i)];
    const std::uint8_t* q = payload + kTrajPoints + kTrajPointBytes * static_cast<std::size_t>(i);
    const std::uint16_t heading = get_u16(q + 16);
    if (heading >= kHeadingFullTurnRaw) return DecodeStatus::kBadField;
    p.x_m = from_raw(get_s32(q + 0), kS32Milli);
    p.y_m = from_raw(get_s32(q + 4), kS32Milli);
    p.vx_mps = from_raw(get_s16(q + 8), kS16Milli);
    p.vy_mps = from_raw(get_s16(q + 10), kS16Milli);
    p.ax_mps2 = from_raw(get_s16(q + 12), kS16Milli);
    p.ay_mps2 = from_raw(get_s16(q + 14), kS16Milli);
    p.heading_rad = heading_from_raw(heading);
    p.heading_rate_radps = from_raw(get_s16(q + 18), kS16FiveThousandth);
    p.heading_accel_radps2 = from_raw(get_s16(q + 20), kS16Milli);
  }
  out = msg;
  return DecodeStatus::kOk;
}

DecodeStatus decode_payload(const std::uint8_t* payload, std::size_t length, StateBeacon& out) {
  if (const DecodeStatus s = check_beacon_length(payload, length); s != DecodeStatus::kOk) return s;
  const std::uint8_t mode = payload[kBeaconMode];
  const std::uint16_t heading = get_u16(payload + kBeaconHeading);
  const std::uint16_t stride = get_u16(payload + kBeaconStride);
  if (mode >= kVesselModeCount || heading >= kHeadingFullTurnRaw || stride < kU16Milli.lo) {
    return DecodeStatus::kBadField;
  }
  StateBeacon msg;
  msg.x_m = from_raw(get_s32(payload + kBeaconX), kS32Milli);
  msg.y_m = from_raw(get_s32(payload + kBeaconY), kS32Milli);
  msg.vx_mps = from_raw(get_s16(payload + kBeaconVx), kS16Milli);
  msg.vy_mps = from_raw(get_s16(payload + kBeaconVy), kS16Milli);
  msg.heading_rad = heading_from_raw(heading);
  msg.mode = static_cast<VesselMode>(mode);
  msg.count = payload[kBeaconCount];
  msg.stride_s = from_raw(stride, kU16Milli);
  for (int i = 0; i < msg.count; ++i) {
    PredictedPosition& p = msg.points[static_cast<std::size_t>(i)];
    const std::uint8_t* q = payload + kBeaconPoints + kBeaconPointBytes * static_cast<std::size_t>(i);
    p.x_m = from_raw(get_s32(q + 0), kS32Milli);
    p.y_m = from_raw(get_s32(q + 4), kS32Milli);
  }
  out = msg;
  return DecodeStatus::kOk;
}

}  // namespace usv::link
