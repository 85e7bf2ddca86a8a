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
// reserved (not available, error, reserved); [lo, hi] is the physical domain beyond the raw range,
// enforced on the value and on the raw value it rounds to.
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

// The usable raw values whose own physical value lies in [lo, hi]. A bound that is no whole number
// of steps (canboat's +-3.1415926 rad) must not let a value just inside it round to the step beyond;
// the 1e-6 step absorbs the division's rounding when the bound is a whole number of steps (90 deg).
inline std::int64_t domain_max_raw(const FieldSpec& f) {
  if (!std::isfinite(f.hi)) return max_raw(f);
  const double steps = std::floor(f.hi / f.resolution + 1e-6);
  return steps < static_cast<double>(max_raw(f)) ? static_cast<std::int64_t>(steps) : max_raw(f);
}
inline std::int64_t domain_min_raw(const FieldSpec& f) {
  if (!std::isfinite(f.lo)) return min_raw(f);
  const double steps = std::ceil(f.lo / f.resolution - 1e-6);
  return steps > static_cast<double>(min_raw(f)) ? static_cast<std::int64_t>(steps) : min_raw(f);
}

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
  if (raw < domain_min_raw(f) || raw > domain_max_raw(f)) return CodecStatus::kOutOfRange;
  return CodecStatus::kOk;
}

// Raw bits -> physical value; the three reserved top values give nullopt.
inline std::optional<double> raw_to_value(std::uint64_t bits, const FieldSpec& f) {
  const std::int64_t raw = f.is_signed ? to_signed(bits, f.bits) : static_cast<std::int64_t>(bits);
  if (raw > max_raw(f)) return std::nullopt;
  return static_cast<double>(raw) * f.resolution;
}

// A signed 64-bit field (129029's latitude, longitude, altitude), beyond FieldSpec's 32 bits. The
// value is scaled by steps_per_unit = 1 / resolution, an exact power of ten, so that encoding is one
// correctly rounded product and decoding one correctly rounded quotient (1e-16 is not exact in
// binary, 1e16 is). The raw range is what a double converts without overflow, |scaled| < 2^63,
// which keeps clear of the three reserved top values and of INT64_MIN (outside canboat's range).
struct Field64Spec {
  double steps_per_unit = 1.0;
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
};

inline constexpr std::int64_t kNaRaw64 = std::numeric_limits<std::int64_t>::max();
inline constexpr std::int64_t kMaxRaw64 = kNaRaw64 - 3;

inline CodecStatus value_to_raw64(double value, const Field64Spec& f, std::int64_t& raw) {
  if (!std::isfinite(value)) return CodecStatus::kNotFinite;
  if (value < f.lo || value > f.hi) return CodecStatus::kOutOfRange;
  const double scaled = value * f.steps_per_unit;
  constexpr double kTwoPow63 = 9223372036854775808.0;
  if (!(std::fabs(scaled) < kTwoPow63)) return CodecStatus::kOutOfRange;  // keeps llround defined
  raw = std::llround(scaled);
  return CodecStatus::kOk;
}

inline std::optional<double> raw64_to_value(std::uint64_t bits, const Field64Spec& f) {
  const auto raw = static_cast<std::int64_t>(bits);  // two's complement (C++20)
  if (raw > kMaxRaw64) return std::nullopt;
  return static_cast<double>(raw) / f.steps_per_unit;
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
  void put64(std::size_t bit_pos, const Field64Spec& f, std::optional<double> value) {
    std::int64_t raw = kNaRaw64;
    if (value) fail(value_to_raw64(*value, f, raw));
    put_bits(data_, bit_pos, 64, static_cast<std::uint64_t>(raw));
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

inline std::optional<double> get_field64(const std::uint8_t* data, std::size_t bit_pos, const Field64Spec& f) {
  return raw64_to_value(get_bits(data, bit_pos, 64), f);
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
