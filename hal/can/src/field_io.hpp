#pragma once
// Internal: little-endian bit packing and scaled-field conversion shared by the message codecs.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>

#include "can/codec_status.hpp"
#include "can/identifier.hpp"
#include "can/pgn.hpp"
#include "hal/can_frame.hpp"

namespace usv::can::detail {

// A numeric field: raw = round(value / resolution) in `bits` bits. The top three raw values are
// reserved (not available, error, reserved); [lo, hi] is the physical domain beyond the raw range.
struct FieldSpec {
  double resolution = 1.0;
  unsigned bits = 8;  // 2..32
  bool is_signed = false;
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
};

constexpr std::int64_t na_raw(const FieldSpec& f) {
  return f.is_signed ? (std::int64_t{1} << (f.bits - 1)) - 1 : (std::int64_t{1} << f.bits) - 1;
}
constexpr std::int64_t max_raw(const FieldSpec& f) { return na_raw(f) - 3; }
constexpr std::int64_t min_raw(const FieldSpec& f) { return f.is_signed ? -(std::int64_t{1} << (f.bits - 1)) : 0; }

// Bit 0 is the least significant bit of data[0] (NMEA 2000 order). width <= 64.
inline void put_bits(std::uint8_t* data, std::size_t pos, unsigned width, std::uint64_t raw) {
  for (unsigned i = 0; i < width; ++i, ++pos) {
    const auto mask = static_cast<std::uint8_t>(1u << (pos % 8u));
    if (((raw >> i) & 1u) != 0) {
      data[pos / 8u] = static_cast<std::uint8_t>(data[pos / 8u] | mask);
    } else {
      data[pos / 8u] = static_cast<std::uint8_t>(data[pos / 8u] & ~mask);
    }
  }
}

inline std::uint64_t get_bits(const std::uint8_t* data, std::size_t pos, unsigned width) {
  std::uint64_t raw = 0;
  for (unsigned i = 0; i < width; ++i, ++pos) {
    if (((data[pos / 8u] >> (pos % 8u)) & 1u) != 0) raw |= std::uint64_t{1} << i;
  }
  return raw;
}

inline std::int64_t to_signed(std::uint64_t raw, unsigned width) {
  const std::uint64_t sign = std::uint64_t{1} << (width - 1);
  return static_cast<std::int64_t>(raw ^ sign) - static_cast<std::int64_t>(sign);
}

// Physical value -> raw integer; never clamps.
inline CodecStatus value_to_raw(double value, const FieldSpec& f, std::int64_t& raw) {
  if (!std::isfinite(value)) return CodecStatus::kNotFinite;
  if (value < f.lo || value > f.hi) return CodecStatus::kOutOfRange;
  const double scaled = value / f.resolution;
  if (!(std::fabs(scaled) < 4.0e18)) return CodecStatus::kOutOfRange;  // keeps llround defined
  raw = std::llround(scaled);
  if (raw < min_raw(f) || raw > max_raw(f)) return CodecStatus::kOutOfRange;
  return CodecStatus::kOk;
}

// Raw bits -> physical value; the three reserved top values give nullopt.
inline std::optional<double> raw_to_value(std::uint64_t bits, const FieldSpec& f) {
  const std::int64_t raw = f.is_signed ? to_signed(bits, f.bits) : static_cast<std::int64_t>(bits);
  if (raw > max_raw(f)) return std::nullopt;
  return static_cast<double>(raw) * f.resolution;
}

// Accumulates fields into a payload buffer; the first error wins and is reported by status().
class FieldWriter {
 public:
  explicit FieldWriter(std::uint8_t* data) : data_(data) {}

  void put(std::size_t bit_pos, const FieldSpec& f, std::optional<double> value) {
    std::int64_t raw = na_raw(f);
    if (value) fail(value_to_raw(*value, f, raw));
    put_bits(data_, bit_pos, f.bits, static_cast<std::uint64_t>(raw));
  }
  void put_raw(std::size_t bit_pos, unsigned width, std::uint64_t raw) { put_bits(data_, bit_pos, width, raw); }
  // Records kOutOfRange when an integer field does not fit its width.
  void put_checked(std::size_t bit_pos, unsigned width, std::uint64_t raw) {
    if ((raw >> width) != 0) fail(CodecStatus::kOutOfRange);
    put_bits(data_, bit_pos, width, raw);
  }
  void fail(CodecStatus s) {
    if (status_ == CodecStatus::kOk) status_ = s;
  }
  CodecStatus status() const { return status_; }

 private:
  std::uint8_t* data_;
  CodecStatus status_ = CodecStatus::kOk;
};

inline std::optional<double> get_field(const std::uint8_t* data, std::size_t bit_pos, const FieldSpec& f) {
  return raw_to_value(get_bits(data, bit_pos, f.bits), f);
}

// The message's PGN, or kWrongPgn when the caller named another one.
inline CodecStatus check_pgn(const Identifier& id, std::uint32_t pgn) {
  return (id.pgn == 0 || id.pgn == pgn) ? CodecStatus::kOk : CodecStatus::kWrongPgn;
}

// Builds an 8-byte single frame; data starts as all 0xFF (unused bytes and reserved bits 1).
struct SingleFrame {
  std::array<std::uint8_t, 8> data{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};
};

inline CodecStatus finish_single(const FieldWriter& w, const SingleFrame& f, const Identifier& id,
                                 std::uint32_t pgn, hal::CanFrame& out) {
  if (const CodecStatus s = check_pgn(id, pgn); s != CodecStatus::kOk) return s;
  if (w.status() != CodecStatus::kOk) return w.status();
  Identifier full = id;
  full.pgn = pgn;
  out.id = pack_identifier(full);
  out.length = 8;
  out.data = f.data;
  return CodecStatus::kOk;
}

inline void put_proprietary_header(std::uint8_t* data) {
  data[0] = static_cast<std::uint8_t>(kProprietaryHeader & 0xFFu);
  data[1] = static_cast<std::uint8_t>(kProprietaryHeader >> 8);
}

inline CodecStatus check_proprietary(const std::uint8_t* payload, std::size_t length, std::size_t needed) {
  if (payload == nullptr || length < needed) return CodecStatus::kBadLength;
  if (payload[0] != (kProprietaryHeader & 0xFFu) || payload[1] != (kProprietaryHeader >> 8)) {
    return CodecStatus::kBadHeader;
  }
  return CodecStatus::kOk;
}

inline CodecStatus check_length(const std::uint8_t* payload, std::size_t length, std::size_t needed) {
  return (payload == nullptr || length < needed) ? CodecStatus::kBadLength : CodecStatus::kOk;
}

}  // namespace usv::can::detail
