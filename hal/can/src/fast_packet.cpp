// Fast-packet splitting: frame 0 = [seq<<5 | 0, length, 6 bytes], frame n = [seq<<5 | n, 7 bytes].
#include "can/fast_packet.hpp"

#include "can/pgn.hpp"

namespace usv::can {

CodecStatus encode_fast_packet(std::uint32_t id29, std::uint8_t sequence, const std::uint8_t* payload,
                               std::size_t length, FastPacketFrames& out) {
  if (sequence > 7) return CodecStatus::kOutOfRange;
  if (payload == nullptr || length == 0 || length > kFastPacketMaxBytes) return CodecStatus::kBadLength;
  const std::size_t frames = fast_packet_frame_count(length);
  if (frames > out.frames.size()) return CodecStatus::kBufferFull;
  std::size_t next = 0;
  for (std::size_t n = 0; n < frames; ++n) {
    hal::CanFrame& f = out.frames[n];
    f.id = id29 & 0x1FFFFFFFu;
    f.length = 8;
    f.data.fill(0xFF);
    f.data[0] = static_cast<std::uint8_t>((sequence << 5) | n);
    std::size_t at = 1;
    if (n == 0) f.data[at++] = static_cast<std::uint8_t>(length);
    for (; at < 8 && next < length; ++at) f.data[at] = payload[next++];
  }
  out.count = static_cast<std::uint8_t>(frames);
  return CodecStatus::kOk;
}

}  // namespace usv::can
