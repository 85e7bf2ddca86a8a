#pragma once
// Fast-packet reassembly with a fixed number of concurrent messages, keyed by (PGN, source, seq).
#include <array>
#include <cstddef>
#include <cstdint>

#include "can/codec_status.hpp"
#include "can/pgn.hpp"
#include "hal/can_frame.hpp"

namespace usv::can {

class FastPacketReassembler {
 public:
  static constexpr std::size_t kSlots = 8;
  // NMEA 2000 allows 750 ms between frames of one fast-packet message.
  static constexpr std::int64_t kDefaultTimeoutNs = 750'000'000;

  struct Completed {
    std::uint32_t pgn;
    std::uint8_t source;
    const std::uint8_t* payload;  // valid until the next push()
    std::size_t length;
  };

  struct Counters {
    std::uint32_t completed = 0;
    std::uint32_t discarded = 0;   // messages dropped for a lost or out-of-order frame
    std::uint32_t orphans = 0;     // continuation frames with no message in progress
    std::uint32_t duplicates = 0;  // repeated frames ignored
    std::uint32_t restarts = 0;    // frame 0 for a key already in progress: old message dropped
    std::uint32_t evicted = 0;     // oldest message dropped because every slot was busy
    std::uint32_t timeouts = 0;    // partial messages older than the timeout dropped
    std::uint32_t rejected = 0;    // frames refused (not fast-packet PGN, bad length)
  };

  explicit FastPacketReassembler(std::int64_t timeout_ns = kDefaultTimeoutNs) : timeout_ns_(timeout_ns) {}

  // kOk with `done` filled when a message completed; kIncomplete while collecting (or a duplicate
  // was ignored); kSequenceError, kBadLength or kWrongPgn for a frame it discarded.
  CodecStatus push(const hal::CanFrame& frame, std::int64_t time_ns, Completed& done);

  const Counters& counters() const { return counters_; }
  // Messages currently being collected.
  std::size_t in_progress() const;
  // Drops every partial message.
  void reset();

 private:
  struct Slot {
    bool active = false;
    std::uint32_t pgn = 0;
    std::uint8_t source = 0;
    std::uint8_t sequence = 0;
    std::uint8_t next_index = 0;
    std::size_t length = 0;    // declared total
    std::size_t received = 0;  // bytes stored so far
    std::int64_t last_ns = 0;
    std::array<std::uint8_t, kFastPacketMaxBytes> data{};
  };

  void expire(std::int64_t time_ns);
  Slot* find(std::uint32_t pgn, std::uint8_t source, std::uint8_t sequence);
  Slot* acquire(std::int64_t time_ns);
  CodecStatus start(Slot& slot, const hal::CanFrame& frame, std::int64_t time_ns, Completed& done);
  CodecStatus append(Slot& slot, const hal::CanFrame& frame, std::uint8_t index, std::int64_t time_ns,
                     Completed& done);
  CodecStatus finish_if_complete(Slot& slot, Completed& done);

  std::array<Slot, kSlots> slots_{};
  std::array<std::uint8_t, kFastPacketMaxBytes> done_{};  // completed payload, kept until next push
  Counters counters_{};
  std::int64_t timeout_ns_;
};

}  // namespace usv::can
