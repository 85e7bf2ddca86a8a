// Fast-packet splitting: frame layout, padding, limits.
#include <gtest/gtest.h>

#include <array>

#include "can/fast_packet.hpp"
#include "can/pgn.hpp"

namespace usv::can {
namespace {

TEST(CanFastPacket, SplitsAndPads) {
  std::array<std::uint8_t, 20> payload{};
  for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<std::uint8_t>(i + 1);
  FastPacketFrames out;
  ASSERT_EQ(encode_fast_packet(0x0DFF1030, 7, payload.data(), payload.size(), out), CodecStatus::kOk);
  ASSERT_EQ(out.count, 3);  // 6 + 7 + 7
  EXPECT_EQ(out.frames[0].data[0], 0xE0);
  EXPECT_EQ(out.frames[0].data[1], 20);
  EXPECT_EQ(out.frames[0].data[2], 1);
  EXPECT_EQ(out.frames[1].data[0], 0xE1);
  EXPECT_EQ(out.frames[1].data[1], 7);
  EXPECT_EQ(out.frames[2].data[0], 0xE2);
  EXPECT_EQ(out.frames[2].data[7], 20);
  for (int n = 0; n < 3; ++n) {
    EXPECT_EQ(out.frames[n].length, 8);
    EXPECT_EQ(out.frames[n].id, 0x0DFF1030u);
  }
  ASSERT_EQ(encode_fast_packet(1, 0, payload.data(), 14, out), CodecStatus::kOk);
  EXPECT_EQ(out.count, 3);
  EXPECT_EQ(out.frames[2].data[1], 14);
  for (int i = 2; i < 8; ++i) EXPECT_EQ(out.frames[2].data[i], 0xFF);
}

TEST(CanFastPacket, Limits) {
  std::array<std::uint8_t, kFastPacketMaxBytes + 1> payload{};
  FastPacketFrames out;
  ASSERT_EQ(encode_fast_packet(1, 0, payload.data(), kFastPacketMaxBytes, out), CodecStatus::kOk);
  EXPECT_EQ(out.count, 32);
  EXPECT_EQ(out.frames[31].data[0], 31);
  ASSERT_EQ(encode_fast_packet(1, 0, payload.data(), 1, out), CodecStatus::kOk);
  EXPECT_EQ(out.count, 1);
  EXPECT_EQ(encode_fast_packet(1, 0, payload.data(), kFastPacketMaxBytes + 1, out), CodecStatus::kBadLength);
  EXPECT_EQ(encode_fast_packet(1, 0, payload.data(), 0, out), CodecStatus::kBadLength);
  EXPECT_EQ(encode_fast_packet(1, 0, nullptr, 5, out), CodecStatus::kBadLength);
  EXPECT_EQ(encode_fast_packet(1, 8, payload.data(), 5, out), CodecStatus::kOutOfRange);
  EXPECT_EQ(out.count, 1);
  EXPECT_EQ(fast_packet_frame_count(6), 1u);
  EXPECT_EQ(fast_packet_frame_count(7), 2u);
  EXPECT_EQ(fast_packet_frame_count(13), 2u);
  EXPECT_EQ(fast_packet_frame_count(14), 3u);
  EXPECT_EQ(fast_packet_frame_count(211), 31u);
}

}  // namespace
}  // namespace usv::can
