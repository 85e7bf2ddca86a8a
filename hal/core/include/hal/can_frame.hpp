#pragma once
// One classical CAN 2.0B frame as the codec and every bus implementation see it.
#include <array>
#include <cstdint>

namespace usv::hal {

inline constexpr std::uint8_t kCanMaxDataBytes = 8;

struct CanFrame {
  std::uint32_t id = 0;  // 29-bit extended identifier, no flag bits
  std::uint8_t length = 0;  // 0..8 data bytes
  std::array<std::uint8_t, kCanMaxDataBytes> data{};
};

inline bool operator==(const CanFrame& a, const CanFrame& b) {
  if (a.id != b.id || a.length != b.length) return false;
  for (std::uint8_t i = 0; i < a.length && i < kCanMaxDataBytes; ++i) {
    if (a.data[i] != b.data[i]) return false;
  }
  return true;
}

}  // namespace usv::hal
