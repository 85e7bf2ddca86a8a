// Fuzz target: the fast-packet reassembler of hal/can (FastPacketReassembler, docs/can.md).
//
// Input: [timeout choice] then records until the input ends (at most 4096):
//   frame:  [selector][dlc][dt][data: min(dlc, 8) bytes]
//           selector bits 0-2: PGN (130578, 0x1FF10, 0x1EF00, 0x1FF42, 0x1FFFF, 129025, 0xFF10, or a
//           raw 32-bit id read next), bits 3-4: source (0x10, 0x20, 0x11, or a byte read next),
//           bits 5-7: priority; dlc % 16 is the frame length (9..15 are invalid lengths);
//           dt advances the clock by dt * 4 ms (255: 10 s); the clock never goes back.
//   inject: [0xFF][length][pgn bit][source][seq][payload bytes]: a well-formed message split by
//           encode_fast_packet and pushed frame after frame at one instant.
//
// Checked on every push: the status is one push() documents; a frame of a PGN that is not
// fast-packet is kWrongPgn, a fast-packet frame shorter than 2 or longer than 8 bytes kBadLength;
// counters never decrease and the one the status names moves (kOk: completed, kWrongPgn /
// kBadLength: rejected, kSequenceError: discarded or orphans); at most kSlots messages in progress;
// a completed message has the PGN and source of the frame that completed it, a fast-packet PGN,
// 1..223 bytes, and its bytes are readable (copied out, then decoded when it is one of ours).
// An injected message must complete exactly at its last frame with exactly its bytes, whatever
// the reassembler held before. The reassembler is heap-allocated so ASan sees reads past it.
#include <cstring>
#include <memory>
#include <vector>

#include "can/codec.hpp"
#include "can/fast_packet.hpp"
#include "can/identifier.hpp"
#include "can/pgn.hpp"
#include "can/reassembler.hpp"
#include "fuzz_support.hpp"

namespace {

using namespace usv::can;
using usv::fuzz::ByteReader;
using usv::hal::CanFrame;

constexpr std::uint32_t kPgns[7] = {kPgnSpeedComponents, kPgnLeaderTrajectory, 0x1EF00u, 0x1FF42u,
                                    0x1FFFFu,            kPgnPositionRapid,    kPgnRollRate};
constexpr std::uint8_t kSources[3] = {0x10, 0x20, 0x11};
constexpr std::int64_t kTimeouts[4] = {FastPacketReassembler::kDefaultTimeoutNs, 0, 1'000'000, 10'000'000'000};

std::uint32_t total(const FastPacketReassembler::Counters& c) {
  return c.completed + c.discarded + c.orphans + c.duplicates + c.restarts + c.evicted + c.timeouts + c.rejected;
}

void check_counters_grow(const FastPacketReassembler::Counters& a, const FastPacketReassembler::Counters& b) {
  FUZZ_CHECK(b.completed >= a.completed && b.discarded >= a.discarded && b.orphans >= a.orphans &&
                 b.duplicates >= a.duplicates && b.restarts >= a.restarts && b.evicted >= a.evicted &&
                 b.timeouts >= a.timeouts && b.rejected >= a.rejected,
             "counters never decrease");
}

// One push with every documented property checked; returns the status (and `done` on kOk).
CodecStatus push_checked(FastPacketReassembler& r, const CanFrame& f, std::int64_t now,
                         FastPacketReassembler::Completed& done) {
  const FastPacketReassembler::Counters before = r.counters();
  done = FastPacketReassembler::Completed{0xDEADu, 0xAA, nullptr, 0xDEADu};
  const CodecStatus s = r.push(f, now, done);
  const FastPacketReassembler::Counters& after = r.counters();
  check_counters_grow(before, after);
  FUZZ_CHECK(r.in_progress() <= FastPacketReassembler::kSlots, "at most kSlots messages in progress");

  const Identifier id = unpack_identifier(f.id);
  if (!is_fast_packet(id.pgn)) {
    FUZZ_CHECK(s == CodecStatus::kWrongPgn, "a frame of a single-frame PGN is kWrongPgn");
  } else if (f.length < 2 || f.length > usv::hal::kCanMaxDataBytes) {
    FUZZ_CHECK(s == CodecStatus::kBadLength, "a fast-packet frame of fewer than 2 or more than 8 bytes is kBadLength");
  }
  switch (s) {
    case CodecStatus::kOk: {
      FUZZ_CHECK(after.completed == before.completed + 1, "kOk counts one completed message");
      FUZZ_CHECK(done.payload != nullptr, "a completed message has a payload");
      FUZZ_CHECK(done.length >= 1 && done.length <= kFastPacketMaxBytes, "completed length 1..223");
      FUZZ_CHECK(done.pgn == id.pgn && done.source == id.source, "completed by a frame of its own PGN and source");
      FUZZ_CHECK(is_fast_packet(done.pgn), "only fast-packet PGNs complete");
      // Read every byte into a block of exactly that size, then decode ours (must not crash).
      std::vector<std::uint8_t> copy(done.payload, done.payload + done.length);
      if (done.pgn == kPgnSpeedComponents) {
        SpeedComponents m;
        (void)decode(copy.data(), copy.size(), m);
      } else if (done.pgn == kPgnLeaderTrajectory) {
        LeaderTrajectory m;
        (void)decode(copy.data(), copy.size(), m);
      }
      break;
    }
    case CodecStatus::kIncomplete: break;
    case CodecStatus::kSequenceError:
      FUZZ_CHECK(after.discarded + after.orphans == before.discarded + before.orphans + 1,
                 "kSequenceError counts one discarded message or one orphan");
      break;
    case CodecStatus::kBadLength:
    case CodecStatus::kWrongPgn: FUZZ_CHECK(after.rejected == before.rejected + 1, "a refused frame counts as rejected"); break;
    default: FUZZ_CHECK(false, "push returned a status it does not document");
  }
  FUZZ_CHECK(total(after) >= total(before), "counters never decrease");
  return s;
}

void push_frame(FastPacketReassembler& r, ByteReader& in, std::uint8_t selector, std::int64_t& now) {
  CanFrame f;
  const unsigned pgn_choice = selector & 7u;
  const unsigned source_choice = (selector >> 3) & 3u;
  if (pgn_choice == 7) {
    f.id = in.raw<std::uint32_t>();  // anything, flag bits included
  } else {
    Identifier id;
    id.priority = static_cast<std::uint8_t>(selector >> 5);
    id.pgn = kPgns[pgn_choice];
    id.source = source_choice == 3 ? in.byte() : kSources[source_choice];
    id.destination = kAddressGlobal;
    f.id = pack_identifier(id);
  }
  f.length = static_cast<std::uint8_t>(in.byte() % 16u);
  const std::uint8_t dt = in.byte();
  now += dt == 255 ? 10'000'000'000 : std::int64_t{dt} * 4'000'000;
  f.data.fill(0xFF);
  std::size_t got = 0;
  const std::uint8_t* bytes = in.take(f.length < 8 ? f.length : 8u, got);
  if (got > 0) std::memcpy(f.data.data(), bytes, got);
  FastPacketReassembler::Completed done{};
  (void)push_checked(r, f, now, done);
}

void inject_message(FastPacketReassembler& r, ByteReader& in, std::int64_t now) {
  const std::size_t length = 1u + in.byte() % kFastPacketMaxBytes;
  Identifier id;
  id.priority = 3;
  id.pgn = (in.byte() & 1u) ? kPgnLeaderTrajectory : kPgnSpeedComponents;
  id.source = in.byte();
  const std::uint8_t seq = in.byte() & 7u;
  std::uint8_t payload[kFastPacketMaxBytes];
  for (std::size_t i = 0; i < length; ++i) payload[i] = static_cast<std::uint8_t>(0xA5u ^ i);
  std::size_t got = 0;
  const std::uint8_t* bytes = in.take(length, got);
  if (got > 0) std::memcpy(payload, bytes, got);

  FastPacketFrames frames;
  FUZZ_CHECK(encode_fast_packet(pack_identifier(id), seq, payload, length, frames) == CodecStatus::kOk,
             "encode_fast_packet of 1..223 bytes");
  FUZZ_CHECK(frames.count == fast_packet_frame_count(length), "frame count");
  for (std::uint8_t k = 0; k < frames.count; ++k) {
    FastPacketReassembler::Completed done{};
    const CodecStatus s = push_checked(r, frames.frames[k], now, done);
    if (k + 1 < frames.count) {
      FUZZ_CHECK(s == CodecStatus::kIncomplete, "a well-formed message is incomplete before its last frame");
    } else {
      FUZZ_CHECK(s == CodecStatus::kOk, "a well-formed message completes at its last frame");
      FUZZ_CHECK(done.length == length && std::memcmp(done.payload, payload, length) == 0,
                 "a well-formed message completes with exactly its bytes");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  auto r = std::make_unique<FastPacketReassembler>(kTimeouts[in.byte() & 3u]);
  std::int64_t now = 1'000'000'000;
  for (int records = 0; !in.empty() && records < 4096; ++records) {
    const std::uint8_t selector = in.byte();
    if (selector == 0xFF) {
      inject_message(*r, in, now);
    } else {
      push_frame(*r, in, selector, now);
    }
  }
  return 0;
}
