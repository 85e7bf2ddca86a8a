#pragma once
// NMEA 2000 fast-packet transport: splitting a payload (<= 223 bytes) into frames.
#include <array>
#include <cstddef>
#include <cstdint>

#include "can/codec_status.hpp"
#include "hal/can_frame.hpp"

namespace usv::can {

struct FastPacketFrames {
  std::array<hal::CanFrame, 32> frames{};
  std::uint8_t count = 0;
};

// Frames needed for a payload of `length` bytes (frame 0 carries 6, the others 7).
constexpr std::size_t fast_packet_frame_count(std::size_t length) {
  return length <= 6 ? 1u : 1u + (length - 6u + 6u) / 7u;
}

// Splits payload into frames of 8 bytes (padding 0xFF). sequence 0..7 else kOutOfRange;
// length 1..223 else kBadLength. `out` is untouched on failure.
CodecStatus encode_fast_packet(std::uint32_t id29, std::uint8_t sequence, const std::uint8_t* payload,
                               std::size_t length, FastPacketFrames& out);

}  // namespace usv::can
