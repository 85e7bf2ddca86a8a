// Fast-packet reassembly: interleaving, loss, duplicates, reordering, wrap, restart, timeout, eviction.
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "can/codec.hpp"
#include "can/pgn.hpp"
#include "can/reassembler.hpp"
#include "trajectory_fixture.hpp"

namespace usv::can {
namespace {

constexpr std::int64_t kMs = 1'000'000;

struct Message {
  std::array<std::uint8_t, kFastPacketMaxBytes> payload{};
  std::size_t length = 0;
  FastPacketFrames frames;
};

// A 30-byte message (5 frames) whose bytes start at `first`.
Message make(std::uint8_t source, std::uint8_t sequence, std::uint8_t first, std::size_t length = 30,
             std::uint32_t pgn = kPgnLeaderTrajectory) {
  Message m;
  m.length = length;
  for (std::size_t i = 0; i < length; ++i) m.payload[i] = static_cast<std::uint8_t>(first + i);
  const std::uint32_t id = pack_identifier({3, pgn, source, 255});
  EXPECT_EQ(encode_fast_packet(id, sequence, m.payload.data(), length, m.frames), CodecStatus::kOk);
  return m;
}

void expect_payload(const FastPacketReassembler::Completed& done, const Message& m, std::uint8_t source) {
  EXPECT_EQ(done.source, source);
  EXPECT_EQ(done.pgn, kPgnLeaderTrajectory);
  ASSERT_EQ(done.length, m.length);
  for (std::size_t i = 0; i < m.length; ++i) ASSERT_EQ(done.payload[i], m.payload[i]) << i;
}

// Pushes frames [from, to) of m; returns the status of the last push.
CodecStatus feed(FastPacketReassembler& r, const Message& m, int from, int to, std::int64_t t_ns,
                 FastPacketReassembler::Completed& done) {
  CodecStatus s = CodecStatus::kIncomplete;
  for (int i = from; i < to; ++i) s = r.push(m.frames.frames[i], t_ns, done);
  return s;
}

TEST(CanReassembler, CompletesAndDecodesATrajectory) {
  const LeaderTrajectory t = test::make_trajectory(3);
  FastPacketFrames frames;
  ASSERT_EQ(encode(t, {3, 0, 0x30, 255}, 6, frames), CodecStatus::kOk);
  FastPacketReassembler r;
  FastPacketReassembler::Completed done{};
  for (int i = 0; i + 1 < frames.count; ++i) ASSERT_EQ(r.push(frames.frames[i], i * kMs, done), CodecStatus::kIncomplete);
  ASSERT_EQ(r.push(frames.frames[frames.count - 1], 40 * kMs, done), CodecStatus::kOk);
  LeaderTrajectory back;
  ASSERT_EQ(decode(done.payload, done.length, back), CodecStatus::kOk);
  EXPECT_EQ(back.count, 11);
  EXPECT_NEAR(back.points[10].x_m, t.points[10].x_m, 1e-3);
  EXPECT_EQ(r.counters().completed, 1u);
  EXPECT_EQ(r.in_progress(), 0u);
}

TEST(CanReassembler, InterleavedSendersOfTheSamePgn) {
  const Message a = make(0x10, 2, 0), b = make(0x11, 2, 100);
  FastPacketReassembler r;
  FastPacketReassembler::Completed done{};
  int completed = 0;
  for (int i = 0; i < a.frames.count; ++i) {
    if (r.push(a.frames.frames[i], i * kMs, done) == CodecStatus::kOk) {
      expect_payload(done, a, 0x10);
      ++completed;
    }
    if (r.push(b.frames.frames[i], i * kMs, done) == CodecStatus::kOk) {
      expect_payload(done, b, 0x11);
      ++completed;
    }
  }
  EXPECT_EQ(completed, 2);
  EXPECT_EQ(r.counters().completed, 2u);
  EXPECT_EQ(r.counters().discarded, 0u);
}

TEST(CanReassembler, LostFrameDiscardsOnlyThatMessage) {
  const Message m1 = make(0x10, 0, 0), m2 = make(0x10, 1, 50);
  FastPacketReassembler r;
  FastPacketReassembler::Completed done{};
  EXPECT_EQ(feed(r, m1, 0, 2, 0, done), CodecStatus::kIncomplete);
  EXPECT_EQ(r.push(m1.frames.frames[3], 1 * kMs, done), CodecStatus::kSequenceError);  // frame 2 lost
  EXPECT_EQ(r.push(m1.frames.frames[4], 2 * kMs, done), CodecStatus::kSequenceError);  // orphan now
  EXPECT_EQ(feed(r, m2, 0, m2.frames.count, 3 * kMs, done), CodecStatus::kOk);
  expect_payload(done, m2, 0x10);
  EXPECT_EQ(r.counters().discarded, 1u);
  EXPECT_EQ(r.counters().orphans, 1u);
  EXPECT_EQ(r.counters().completed, 1u);
}

TEST(CanReassembler, DuplicatedFramesAreIgnored) {
  const Message m = make(0x10, 4, 7);
  FastPacketReassembler r;
  FastPacketReassembler::Completed done{};
  EXPECT_EQ(r.push(m.frames.frames[0], 0, done), CodecStatus::kIncomplete);
  EXPECT_EQ(r.push(m.frames.frames[0], 0, done), CodecStatus::kIncomplete);  // frame 0 twice
  EXPECT_EQ(feed(r, m, 1, 3, kMs, done), CodecStatus::kIncomplete);
  EXPECT_EQ(r.push(m.frames.frames[2], kMs, done), CodecStatus::kIncomplete);  // frame 2 twice
  EXPECT_EQ(r.push(m.frames.frames[1], kMs, done), CodecStatus::kIncomplete);  // an old one late
  EXPECT_EQ(feed(r, m, 3, m.frames.count, 2 * kMs, done), CodecStatus::kOk);
  expect_payload(done, m, 0x10);
  EXPECT_EQ(r.counters().duplicates, 3u);
  EXPECT_EQ(r.counters().discarded, 0u);
}

TEST(CanReassembler, OutOfOrderFrameDiscardsTheMessage) {
  const Message m = make(0x10, 3, 0), next = make(0x10, 4, 9);
  FastPacketReassembler r;
  FastPacketReassembler::Completed done{};
  EXPECT_EQ(r.push(m.frames.frames[0], 0, done), CodecStatus::kIncomplete);
  EXPECT_EQ(r.push(m.frames.frames[2], 0, done), CodecStatus::kSequenceError);
  EXPECT_EQ(r.push(m.frames.frames[1], 0, done), CodecStatus::kSequenceError);
  EXPECT_EQ(feed(r, m, 3, m.frames.count, 0, done), CodecStatus::kSequenceError);
  EXPECT_EQ(r.counters().completed, 0u);
  EXPECT_EQ(feed(r, next, 0, next.frames.count, kMs, done), CodecStatus::kOk);
  expect_payload(done, next, 0x10);
}

TEST(CanReassembler, SequenceCounterWraps) {
  FastPacketReassembler r;
  FastPacketReassembler::Completed done{};
  for (int k = 0; k < 20; ++k) {  // sequences 0..7, 0..7, 0..3
    const Message m = make(0x10, static_cast<std::uint8_t>(k % 8), static_cast<std::uint8_t>(k));
    ASSERT_EQ(feed(r, m, 0, m.frames.count, k * 100 * kMs, done), CodecStatus::kOk) << k;
    expect_payload(done, m, 0x10);
  }
  // A message with sequence 7 cut short, then sequence 0: the new one still completes.
  const Message m7 = make(0x10, 7, 1), m0 = make(0x10, 0, 2);
  EXPECT_EQ(feed(r, m7, 0, 2, 3000 * kMs, done), CodecStatus::kIncomplete);
  EXPECT_EQ(feed(r, m0, 0, m0.frames.count, 3001 * kMs, done), CodecStatus::kOk);
  expect_payload(done, m0, 0x10);
  EXPECT_EQ(r.counters().completed, 21u);
  EXPECT_EQ(r.counters().discarded, 1u);
  EXPECT_EQ(r.in_progress(), 0u);
}

TEST(CanReassembler, NewFrameZeroWithTheSameKeyRestarts) {
  const Message old = make(0x10, 5, 0), fresh = make(0x10, 5, 200, 20);
  FastPacketReassembler r;
  FastPacketReassembler::Completed done{};
  EXPECT_EQ(feed(r, old, 0, 3, 0, done), CodecStatus::kIncomplete);
  EXPECT_EQ(feed(r, fresh, 0, fresh.frames.count, kMs, done), CodecStatus::kOk);
  expect_payload(done, fresh, 0x10);
  EXPECT_EQ(r.counters().restarts, 1u);
}

TEST(CanReassembler, StalePartialMessagesTimeOut) {
  const Message m = make(0x10, 1, 0);
  FastPacketReassembler r(100 * kMs);
  FastPacketReassembler::Completed done{};
  EXPECT_EQ(feed(r, m, 0, 2, 0, done), CodecStatus::kIncomplete);
  EXPECT_EQ(r.in_progress(), 1u);
  EXPECT_EQ(r.push(m.frames.frames[2], 101 * kMs, done), CodecStatus::kSequenceError);
  EXPECT_EQ(r.counters().timeouts, 1u);
  EXPECT_EQ(r.in_progress(), 0u);
  // Within the timeout between frames it completes, however long the whole message takes.
  EXPECT_EQ(feed(r, m, 0, 1, 200 * kMs, done), CodecStatus::kIncomplete);
  for (int i = 1; i < m.frames.count; ++i) {
    const CodecStatus s = r.push(m.frames.frames[i], (200 + 90 * i) * kMs, done);
    EXPECT_EQ(s, i + 1 == m.frames.count ? CodecStatus::kOk : CodecStatus::kIncomplete);
  }
}

TEST(CanReassembler, EvictsTheOldestWhenEverySlotIsBusy) {
  FastPacketReassembler r;
  FastPacketReassembler::Completed done{};
  std::vector<Message> messages;
  for (std::uint8_t s = 0; s < FastPacketReassembler::kSlots + 1; ++s) messages.push_back(make(s, 0, s));
  for (std::size_t k = 0; k < messages.size(); ++k) {
    EXPECT_EQ(r.push(messages[k].frames.frames[0], static_cast<std::int64_t>(k) * kMs, done),
              CodecStatus::kIncomplete);
  }
  EXPECT_EQ(r.counters().evicted, 1u);
  EXPECT_EQ(r.in_progress(), FastPacketReassembler::kSlots);
  EXPECT_EQ(r.push(messages[0].frames.frames[1], 20 * kMs, done), CodecStatus::kSequenceError);
  EXPECT_EQ(feed(r, messages.back(), 1, messages.back().frames.count, 20 * kMs, done), CodecStatus::kOk);
}

TEST(CanReassembler, RejectsSingleFramePgnsAndBadFrames) {
  FastPacketReassembler r;
  FastPacketReassembler::Completed done{};
  hal::CanFrame f;
  f.id = pack_identifier({3, kPgnAttitude, 1, 255});
  f.length = 8;
  EXPECT_EQ(r.push(f, 0, done), CodecStatus::kWrongPgn);
  f.id = pack_identifier({2, kPgnSpeedComponents, 1, 255});
  f.length = 1;
  EXPECT_EQ(r.push(f, 0, done), CodecStatus::kBadLength);
  f.length = 8;
  f.data = {0x00, 0x00, 1, 2, 3, 4, 5, 6};  // declared length 0
  EXPECT_EQ(r.push(f, 0, done), CodecStatus::kBadLength);
  f.data[1] = 224;
  EXPECT_EQ(r.push(f, 0, done), CodecStatus::kBadLength);
  f.data[1] = 5;  // a message that fits frame 0 completes at once
  ASSERT_EQ(r.push(f, 0, done), CodecStatus::kOk);
  EXPECT_EQ(done.length, 5u);
  EXPECT_EQ(done.payload[4], 5);
  EXPECT_EQ(r.counters().rejected, 4u);
}

TEST(CanReassembler, ResetDropsEveryPartialMessage) {
  const Message a = make(0x10, 1, 0), b = make(0x11, 2, 40);
  FastPacketReassembler r;
  FastPacketReassembler::Completed done{};
  EXPECT_EQ(feed(r, a, 0, 2, 0, done), CodecStatus::kIncomplete);
  EXPECT_EQ(feed(r, b, 0, 3, 0, done), CodecStatus::kIncomplete);
  ASSERT_EQ(r.in_progress(), 2u);
  r.reset();
  EXPECT_EQ(r.in_progress(), 0u);
  // Their next frames have no message to join any more.
  EXPECT_EQ(r.push(a.frames.frames[2], kMs, done), CodecStatus::kSequenceError);
  EXPECT_EQ(r.push(b.frames.frames[3], kMs, done), CodecStatus::kSequenceError);
  EXPECT_EQ(r.counters().orphans, 2u);
  // A message sent after the reset completes as usual.
  EXPECT_EQ(feed(r, a, 0, a.frames.count, 2 * kMs, done), CodecStatus::kOk);
  expect_payload(done, a, 0x10);
}

TEST(CanReassembler, EvictsTheLeastRecentlyFedMessageNotTheFirstSlot) {
  FastPacketReassembler r;
  FastPacketReassembler::Completed done{};
  std::vector<Message> messages;
  for (std::uint8_t s = 0; s < FastPacketReassembler::kSlots + 1; ++s) messages.push_back(make(s, 0, s));
  for (std::size_t k = 0; k < FastPacketReassembler::kSlots; ++k) {
    ASSERT_EQ(r.push(messages[k].frames.frames[0], static_cast<std::int64_t>(k) * kMs, done),
              CodecStatus::kIncomplete);
  }
  // Source 0 (first slot) is fed again, so source 1 is now the least recently fed.
  ASSERT_EQ(r.push(messages[0].frames.frames[1], 10 * kMs, done), CodecStatus::kIncomplete);
  ASSERT_EQ(r.push(messages.back().frames.frames[0], 11 * kMs, done), CodecStatus::kIncomplete);
  EXPECT_EQ(r.counters().evicted, 1u);
  EXPECT_EQ(r.in_progress(), FastPacketReassembler::kSlots);
  EXPECT_EQ(r.push(messages[1].frames.frames[1], 12 * kMs, done), CodecStatus::kSequenceError);  // evicted
  EXPECT_EQ(r.counters().orphans, 1u);
  EXPECT_EQ(feed(r, messages[0], 2, messages[0].frames.count, 13 * kMs, done), CodecStatus::kOk);
  expect_payload(done, messages[0], 0);
  EXPECT_EQ(feed(r, messages[2], 1, messages[2].frames.count, 14 * kMs, done), CodecStatus::kOk);
  expect_payload(done, messages[2], 2);
}

TEST(CanReassembler, FrameZeroAfterLaterFramesOrWithAnotherLengthRestarts) {
  // Frame 0 again after frame 1 is not "right after itself": the sender restarted the message.
  const Message m = make(0x10, 6, 3);
  FastPacketReassembler r;
  FastPacketReassembler::Completed done{};
  EXPECT_EQ(feed(r, m, 0, 2, 0, done), CodecStatus::kIncomplete);
  EXPECT_EQ(r.push(m.frames.frames[0], kMs, done), CodecStatus::kIncomplete);
  EXPECT_EQ(r.counters().restarts, 1u);
  EXPECT_EQ(r.counters().duplicates, 0u);
  EXPECT_EQ(feed(r, m, 1, m.frames.count, 2 * kMs, done), CodecStatus::kOk);
  expect_payload(done, m, 0x10);

  // Same key and the same first bytes but another declared length: a new message, not a duplicate.
  const Message longer = make(0x10, 2, 0, 30), shorter = make(0x10, 2, 0, 20);
  EXPECT_EQ(r.push(longer.frames.frames[0], 3 * kMs, done), CodecStatus::kIncomplete);
  EXPECT_EQ(r.push(shorter.frames.frames[0], 3 * kMs, done), CodecStatus::kIncomplete);
  EXPECT_EQ(r.counters().restarts, 2u);
  EXPECT_EQ(feed(r, shorter, 1, shorter.frames.count, 4 * kMs, done), CodecStatus::kOk);
  expect_payload(done, shorter, 0x10);

  // Same length, a different byte in frame 0: also a restart, and the new bytes are kept.
  const Message first = make(0x10, 3, 0), second = make(0x10, 3, 1);
  EXPECT_EQ(r.push(first.frames.frames[0], 5 * kMs, done), CodecStatus::kIncomplete);
  EXPECT_EQ(r.push(second.frames.frames[0], 5 * kMs, done), CodecStatus::kIncomplete);
  EXPECT_EQ(r.counters().restarts, 3u);
  EXPECT_EQ(feed(r, second, 1, second.frames.count, 6 * kMs, done), CodecStatus::kOk);
  expect_payload(done, second, 0x10);
  EXPECT_EQ(r.counters().duplicates, 0u);
}

TEST(CanReassembler, RejectsFramesLongerThanEightBytes) {
  const Message m = make(0x10, 1, 0);
  FastPacketReassembler r;
  FastPacketReassembler::Completed done{};
  hal::CanFrame f = m.frames.frames[0];
  f.length = 9;  // a corrupted length field from a driver
  EXPECT_EQ(r.push(f, 0, done), CodecStatus::kBadLength);
  EXPECT_EQ(r.counters().rejected, 1u);
  EXPECT_EQ(r.in_progress(), 0u);
}

}  // namespace
}  // namespace usv::can
