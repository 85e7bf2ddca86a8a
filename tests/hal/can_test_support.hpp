#pragma once
// Frames numbered through their data bytes, so that order, copies and corruption can be read
// back from what arrives.
#include <cstdint>

#include "hal/can_bus.hpp"
#include "hal/can_frame.hpp"

namespace usv::hal::test {

// NMEA 2000 identifier: priority (3 bits), PGN (18 bits), source address (8 bits).
constexpr std::uint32_t n2k_id(std::uint32_t priority, std::uint32_t pgn, std::uint32_t source) {
  return (priority << 26) | (pgn << 8) | source;
}

inline constexpr std::uint32_t kHeadingPgn = 127250;   // PDU2: PS is part of the PGN
inline constexpr std::uint32_t kPositionPgn = 129025;
inline constexpr std::uint32_t kHeadingId = n2k_id(2, kHeadingPgn, 0x10);
inline constexpr std::uint32_t kPositionId = n2k_id(2, kPositionPgn, 0x10);

inline CanFrame numbered_frame(std::uint32_t id, std::uint32_t number) {
  CanFrame frame;
  frame.id = id;
  frame.length = 8;
  for (std::size_t i = 0; i < 4; ++i) frame.data[i] = static_cast<std::uint8_t>(number >> (8 * i));
  for (std::size_t i = 4; i < 8; ++i) frame.data[i] = static_cast<std::uint8_t>(0xA0 + i);
  return frame;
}

inline std::uint32_t number_of(const CanFrame& frame) {
  std::uint32_t number = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    number |= static_cast<std::uint32_t>(frame.data[i]) << (8 * i);
  }
  return number;
}

}  // namespace usv::hal::test
