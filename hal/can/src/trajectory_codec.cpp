// The leader's assumed trajectory (proprietary fast-packet): header, time, stride, flags, count, points.
#include <array>
#include <cmath>
#include <numbers>

#include "can/codec.hpp"
#include "can/pgn.hpp"
#include "field_io.hpp"

namespace usv::can {
namespace {

using detail::FieldSpec;
constexpr FieldSpec kAbsPosition{1e-3, 32, true};
constexpr FieldSpec kRelPosition{1e-3, 16, true};
constexpr FieldSpec kVelocity{1e-3, 16, true};
constexpr FieldSpec kAccel{1e-4, 16, true};
constexpr FieldSpec kHeading{1e-4, 16, false};
constexpr FieldSpec kHeadingRate{1e-4, 16, true};
constexpr std::size_t kHeaderBytes = 9;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr std::int64_t kHeadingFullTurnRaw = 62832;  // round(2 pi / 1e-4)

// Heading wrapped to [0, 2 pi) before quantization; a value rounding to 2 pi becomes 0.
CodecStatus heading_to_raw(double heading_rad, std::int64_t& raw) {
  if (!std::isfinite(heading_rad)) return CodecStatus::kNotFinite;
  double wrapped = std::fmod(heading_rad, kTwoPi);
  if (wrapped < 0.0) wrapped += kTwoPi;
  const CodecStatus s = detail::value_to_raw(wrapped, kHeading, raw);
  if (raw >= kHeadingFullTurnRaw) raw = 0;
  return s;
}

// Writes the common part of a point (velocity, acceleration, heading terms), 14 bytes.
void put_dynamics(detail::FieldWriter& w, std::size_t bit, const TrajectoryPoint& p) {
  std::int64_t raw = 0;
  const std::array<double, 4> values = {p.vx_mps, p.vy_mps, p.ax_mps2, p.ay_mps2};
  const std::array<const FieldSpec*, 4> specs = {&kVelocity, &kVelocity, &kAccel, &kAccel};
  for (std::size_t i = 0; i < values.size(); ++i, bit += 16) {
    w.fail(detail::value_to_raw(values[i], *specs[i], raw));
    w.put_raw(bit, 16, static_cast<std::uint64_t>(raw));
  }
  w.fail(heading_to_raw(p.heading_rad, raw));
  w.put_raw(bit, 16, static_cast<std::uint64_t>(raw));
  w.fail(detail::value_to_raw(p.heading_rate_radps, kHeadingRate, raw));
  w.put_raw(bit + 16, 16, static_cast<std::uint64_t>(raw));
  w.fail(detail::value_to_raw(p.heading_accel_radps2, kHeadingRate, raw));
  w.put_raw(bit + 32, 16, static_cast<std::uint64_t>(raw));
}

// A required (non-optional) field: a reserved raw value is kOutOfRange.
bool get_required(const std::uint8_t* data, std::size_t bit, const FieldSpec& f, double& value) {
  const auto v = detail::get_field(data, bit, f);
  if (!v) return false;
  value = *v;
  return true;
}

bool get_dynamics(const std::uint8_t* data, std::size_t bit, TrajectoryPoint& p) {
  return get_required(data, bit, kVelocity, p.vx_mps) && get_required(data, bit + 16, kVelocity, p.vy_mps) &&
         get_required(data, bit + 32, kAccel, p.ax_mps2) && get_required(data, bit + 48, kAccel, p.ay_mps2) &&
         get_required(data, bit + 64, kHeading, p.heading_rad) &&
         get_required(data, bit + 80, kHeadingRate, p.heading_rate_radps) &&
         get_required(data, bit + 96, kHeadingRate, p.heading_accel_radps2);
}

}  // namespace

CodecStatus encode_payload(const LeaderTrajectory& msg, std::uint8_t* out, std::size_t& length) {
  if (msg.count > kTrajectoryMaxPoints) return CodecStatus::kOutOfRange;
  std::array<std::uint8_t, kFastPacketMaxBytes> data{};
  detail::put_proprietary_header(data.data());
  detail::FieldWriter w(data.data());
  w.put_raw(16, 32, msg.time_ms);
  w.put_raw(48, 8, msg.stride_steps);
  w.put_raw(56, 8, msg.flags);
  w.put_raw(64, 8, msg.count);
  std::size_t byte = kHeaderBytes;
  std::int64_t x0 = 0;
  std::int64_t y0 = 0;
  for (std::uint8_t i = 0; i < msg.count; ++i) {
    const TrajectoryPoint& p = msg.points[i];
    std::int64_t x = 0;
    std::int64_t y = 0;
    w.fail(detail::value_to_raw(p.x_m, kAbsPosition, x));
    w.fail(detail::value_to_raw(p.y_m, kAbsPosition, y));
    if (i == 0) {
      x0 = x;
      y0 = y;
      w.put_raw(byte * 8, 32, static_cast<std::uint64_t>(x));
      w.put_raw(byte * 8 + 32, 32, static_cast<std::uint64_t>(y));
      byte += 8;
    } else {
      // Offsets in raw units so every point is quantized exactly like point 0.
      const std::int64_t dx = x - x0;
      const std::int64_t dy = y - y0;
      if (dx < detail::min_raw(kRelPosition) || dx > detail::max_raw(kRelPosition) ||
          dy < detail::min_raw(kRelPosition) || dy > detail::max_raw(kRelPosition)) {
        w.fail(CodecStatus::kOutOfRange);
      }
      w.put_raw(byte * 8, 16, static_cast<std::uint64_t>(dx));
      w.put_raw(byte * 8 + 16, 16, static_cast<std::uint64_t>(dy));
      byte += 4;
    }
    put_dynamics(w, byte * 8, p);
    byte += 14;
  }
  if (w.status() != CodecStatus::kOk) return w.status();
  for (std::size_t b = 0; b < byte; ++b) out[b] = data[b];
  length = byte;
  return CodecStatus::kOk;
}

CodecStatus encode(const LeaderTrajectory& msg, const Identifier& id, std::uint8_t sequence,
                   FastPacketFrames& out) {
  if (const auto s = detail::check_pgn(id, kPgnLeaderTrajectory); s != CodecStatus::kOk) return s;
  std::array<std::uint8_t, kFastPacketMaxBytes> data{};
  std::size_t length = 0;
  if (const auto s = encode_payload(msg, data.data(), length); s != CodecStatus::kOk) return s;
  Identifier full = id;
  full.pgn = kPgnLeaderTrajectory;
  return encode_fast_packet(pack_identifier(full), sequence, data.data(), length, out);
}

CodecStatus decode(const std::uint8_t* payload, std::size_t length, LeaderTrajectory& out) {
  if (const auto s = detail::check_proprietary(payload, length, kHeaderBytes); s != CodecStatus::kOk) return s;
  const std::uint8_t count = payload[8];
  if (count > kTrajectoryMaxPoints) return CodecStatus::kOutOfRange;
  if (length != trajectory_payload_bytes(count)) return CodecStatus::kBadLength;
  LeaderTrajectory msg;
  msg.time_ms = static_cast<std::uint32_t>(detail::get_bits(payload, 16, 32));
  msg.stride_steps = payload[6];
  msg.flags = payload[7];
  msg.count = count;
  std::size_t byte = kHeaderBytes;
  for (std::uint8_t i = 0; i < count; ++i) {
    TrajectoryPoint& p = msg.points[i];
    if (i == 0) {
      if (!get_required(payload, byte * 8, kAbsPosition, p.x_m) ||
          !get_required(payload, byte * 8 + 32, kAbsPosition, p.y_m)) {
        return CodecStatus::kOutOfRange;
      }
      byte += 8;
    } else {
      const auto dx = detail::to_signed(detail::get_bits(payload, byte * 8, 16), 16);
      const auto dy = detail::to_signed(detail::get_bits(payload, byte * 8 + 16, 16), 16);
      if (dx > detail::max_raw(kRelPosition) || dy > detail::max_raw(kRelPosition)) {
        return CodecStatus::kOutOfRange;
      }
      const auto x0 = detail::to_signed(detail::get_bits(payload, kHeaderBytes * 8, 32), 32);
      const auto y0 = detail::to_signed(detail::get_bits(payload, kHeaderBytes * 8 + 32, 32), 32);
      p.x_m = static_cast<double>(x0 + dx) * kRelPosition.resolution;
      p.y_m = static_cast<double>(y0 + dy) * kRelPosition.resolution;
      byte += 4;
    }
    if (!get_dynamics(payload, byte * 8, p)) return CodecStatus::kOutOfRange;
    byte += 14;
  }
  out = msg;
  return CodecStatus::kOk;
}

}  // namespace usv::can
