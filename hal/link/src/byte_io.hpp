#pragma once
// Internal: little-endian integers and IEEE 754 binary64 at fixed offsets, and the scaled-integer
// fields of the link's messages (docs/link.md, "Datagrams").
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "link/datagram.hpp"

namespace usv::link::detail {

inline void put_u16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v & 0xFFu);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
inline void put_u32(std::uint8_t* p, std::uint32_t v) {
  for (unsigned i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>((v >> (8u * i)) & 0xFFu);
}
inline void put_u64(std::uint8_t* p, std::uint64_t v) {
  for (unsigned i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>((v >> (8u * i)) & 0xFFu);
}
inline std::uint16_t get_u16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (static_cast<unsigned>(p[1]) << 8));
}
inline std::uint32_t get_u32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  for (unsigned i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p[i]) << (8u * i);
  return v;
}
inline std::uint64_t get_u64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (unsigned i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8u * i);
  return v;
}
inline std::int16_t get_s16(const std::uint8_t* p) { return std::bit_cast<std::int16_t>(get_u16(p)); }
inline std::int32_t get_s32(const std::uint8_t* p) { return std::bit_cast<std::int32_t>(get_u32(p)); }

// A scaled integer field: raw = round(value * per_unit) in [lo, hi]; decoded = raw / per_unit
// (a division, so that e.g. raw 50 ms decodes to the double nearest 0.05 s).
struct Scaled {
  double per_unit;  // raw steps per unit (1000 for millimetres)
  std::int64_t lo;
  std::int64_t hi;
};
inline constexpr Scaled kS32Milli{1000.0, INT32_MIN, INT32_MAX};
inline constexpr Scaled kS16Milli{1000.0, INT16_MIN, INT16_MAX};
inline constexpr Scaled kS16FiveThousandth{5000.0, INT16_MIN, INT16_MAX};
inline constexpr Scaled kU16Milli{1000.0, 1, UINT16_MAX};  // strides: 0 is not a stride
// Heading u16 in 1e-4 rad: [0, 2 pi) is raw 0..62831.
inline constexpr double kHeadingPerRad = 10000.0;
inline constexpr std::int64_t kHeadingFullTurnRaw = 62832;  // round(2 pi * 1e4)

// Accumulates encode failures; the first one wins.
class Encoder {
 public:
  void fail(EncodeStatus s) {
    if (status_ == EncodeStatus::kOk) status_ = s;
  }
  EncodeStatus status() const { return status_; }

  std::int64_t scaled(double value, const Scaled& f) {
    if (!std::isfinite(value)) {
      fail(EncodeStatus::kNotFinite);
      return 0;
    }
    const double x = value * f.per_unit;
    // Compared before rounding so that llround stays defined.
    if (!(x >= static_cast<double>(f.lo) - 0.5 && x <= static_cast<double>(f.hi) + 0.5)) {
      fail(EncodeStatus::kOutOfRange);
      return 0;
    }
    const std::int64_t raw = std::llround(x);
    if (raw < f.lo || raw > f.hi) {
      fail(EncodeStatus::kOutOfRange);
      return 0;
    }
    return raw;
  }

  // Wrapped into [0, 2 pi) first; a value rounding to 2 pi is 0.
  std::uint16_t heading(double heading_rad) {
    if (!std::isfinite(heading_rad)) {
      fail(EncodeStatus::kNotFinite);
      return 0;
    }
    constexpr double kTwoPi = 6.283185307179586476925;
    double wrapped = std::fmod(heading_rad, kTwoPi);
    if (wrapped < 0.0) wrapped += kTwoPi;
    std::int64_t raw = std::llround(wrapped * kHeadingPerRad);
    if (raw >= kHeadingFullTurnRaw || raw < 0) raw = 0;
    return static_cast<std::uint16_t>(raw);
  }

 private:
  EncodeStatus status_ = EncodeStatus::kOk;
};

inline double from_raw(std::int64_t raw, const Scaled& f) { return static_cast<double>(raw) / f.per_unit; }
inline double heading_from_raw(std::uint16_t raw) { return static_cast<double>(raw) / kHeadingPerRad; }

}  // namespace usv::link::detail
