// Fast-packet reassembly: one slot per message in progress; strict in-order frames, bounded loops.
#include "can/reassembler.hpp"

#include <algorithm>

#include "can/identifier.hpp"

namespace usv::can {

std::size_t FastPacketReassembler::in_progress() const {
  return static_cast<std::size_t>(std::count_if(slots_.begin(), slots_.end(), [](const Slot& s) { return s.active; }));
}

void FastPacketReassembler::reset() {
  for (Slot& s : slots_) s.active = false;
}

void FastPacketReassembler::expire(std::int64_t time_ns) {
  for (Slot& s : slots_) {
    if (s.active && time_ns - s.last_ns > timeout_ns_) {
      s.active = false;
      ++counters_.timeouts;
    }
  }
}

FastPacketReassembler::Slot* FastPacketReassembler::find(std::uint32_t pgn, std::uint8_t source,
                                                         std::uint8_t sequence) {
  auto* const it = std::find_if(slots_.begin(), slots_.end(), [&](const Slot& s) {
    return s.active && s.pgn == pgn && s.source == source && s.sequence == sequence;
  });
  return it == slots_.end() ? nullptr : it;
}

FastPacketReassembler::Slot* FastPacketReassembler::acquire(std::int64_t time_ns) {
  Slot* oldest = slots_.data();
  for (Slot& s : slots_) {
    if (!s.active) return &s;
    if (s.last_ns < oldest->last_ns) oldest = &s;
  }
  (void)time_ns;
  ++counters_.evicted;  // every slot busy: the least recently fed message loses
  oldest->active = false;
  return oldest;
}

CodecStatus FastPacketReassembler::finish_if_complete(Slot& slot, Completed& done) {
  if (slot.received < slot.length) return CodecStatus::kIncomplete;
  // Copy out so the slot is free at once and the payload stays valid until the next push.
  for (std::size_t i = 0; i < slot.length; ++i) done_[i] = slot.data[i];
  done = Completed{slot.pgn, slot.source, done_.data(), slot.length};
  slot.active = false;
  ++counters_.completed;
  return CodecStatus::kOk;
}

CodecStatus FastPacketReassembler::start(Slot& slot, const hal::CanFrame& frame, std::int64_t time_ns,
                                         Completed& done) {
  slot.active = true;
  slot.next_index = 1;
  slot.length = frame.data[1];
  slot.received = 0;
  slot.last_ns = time_ns;
  for (std::size_t at = 2; at < frame.length && slot.received < slot.length; ++at) {
    slot.data[slot.received++] = frame.data[at];
  }
  return finish_if_complete(slot, done);
}

CodecStatus FastPacketReassembler::append(Slot& slot, const hal::CanFrame& frame, std::uint8_t index,
                                          std::int64_t time_ns, Completed& done) {
  if (index < slot.next_index) {  // already have it: a repeated frame
    ++counters_.duplicates;
    return CodecStatus::kIncomplete;
  }
  if (index > slot.next_index) {  // a frame was lost or arrived late: the message cannot complete
    slot.active = false;
    ++counters_.discarded;
    return CodecStatus::kSequenceError;
  }
  ++slot.next_index;
  slot.last_ns = time_ns;
  for (std::size_t at = 1; at < frame.length && slot.received < slot.length; ++at) {
    slot.data[slot.received++] = frame.data[at];
  }
  return finish_if_complete(slot, done);
}

CodecStatus FastPacketReassembler::push(const hal::CanFrame& frame, std::int64_t time_ns, Completed& done) {
  expire(time_ns);
  const Identifier id = unpack_identifier(frame.id);
  if (!is_fast_packet(id.pgn)) {
    ++counters_.rejected;
    return CodecStatus::kWrongPgn;
  }
  if (frame.length < 2 || frame.length > hal::kCanMaxDataBytes) {
    ++counters_.rejected;
    return CodecStatus::kBadLength;
  }
  const auto sequence = static_cast<std::uint8_t>(frame.data[0] >> 5);
  const auto index = static_cast<std::uint8_t>(frame.data[0] & 0x1Fu);
  Slot* slot = find(id.pgn, id.source, sequence);

  if (index != 0) {
    if (slot == nullptr) {
      ++counters_.orphans;
      return CodecStatus::kSequenceError;
    }
    return append(*slot, frame, index, time_ns, done);
  }

  const std::uint8_t length = frame.data[1];
  if (length == 0 || length > kFastPacketMaxBytes) {
    ++counters_.rejected;
    return CodecStatus::kBadLength;
  }
  if (slot != nullptr) {
    // The same frame 0 again right after itself is a duplicate; otherwise a fresh message restarts.
    // "The same" includes its length: a longer frame 0 after a short one with equal leading bytes
    // is a new frame (taking it for a duplicate would shift every later byte of the message).
    const std::size_t in_frame = static_cast<std::size_t>(frame.length) - 2u;
    const std::size_t carried = in_frame < std::size_t{length} ? in_frame : std::size_t{length};
    bool same = slot->next_index == 1 && slot->length == length && slot->received == carried;
    for (std::size_t at = 2; same && at < frame.length && at - 2 < slot->received; ++at) {
      same = slot->data[at - 2] == frame.data[at];
    }
    if (same) {
      ++counters_.duplicates;
      return CodecStatus::kIncomplete;
    }
    ++counters_.restarts;
    return start(*slot, frame, time_ns, done);
  }
  // A sender has one message per PGN in flight: a fresh sequence abandons its previous message.
  for (Slot& s : slots_) {
    if (s.active && s.pgn == id.pgn && s.source == id.source) {
      s.active = false;
      ++counters_.discarded;
    }
  }
  Slot* fresh = acquire(time_ns);
  fresh->pgn = id.pgn;
  fresh->source = id.source;
  fresh->sequence = sequence;
  return start(*fresh, frame, time_ns, done);
}

}  // namespace usv::can
