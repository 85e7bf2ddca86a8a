#pragma once
/// GNSS time on the vessel (PGN 126992 from its receiver, on its own bus): the offset of GNSS time
/// from the loop's monotonic clock, so that the age of a datagram stamped with its sender's GNSS
/// time is known whatever the two computers' clocks say (docs/link.md). The offset is taken from
/// the latest frame; a vessel clock that drifts is corrected at every frame (1 Hz). A frame whose
/// offset is more than kMaxStepNs from the current one is an outlier (a corrupted frame) and is
/// refused, unless kConfirmFrames frames in a row agree on the new offset (the time really stepped).
#include <cstdint>

#include "can/time_messages.hpp"

namespace usv::fw {

class GnssClock {
 public:
  /// Largest change of the offset taken from one frame: 50 ms, far above a drift of 100 ppm over
  /// the 1 s between frames, far below what one flipped bit of the date or the time makes.
  static constexpr std::int64_t kMaxStepNs = 50'000'000;
  static constexpr int kConfirmFrames = 3;

  /// A 126992 received at rx_ns (monotonic); false (nothing changed) when it has no time or is
  /// refused as an outlier.
  bool on_system_time(const can::SystemTime& msg, std::int64_t rx_ns);
  /// Whether a GNSS time has been received since start-up.
  bool valid() const { return valid_; }
  /// GNSS time (ns since the Unix epoch) at monotonic time local_ns; valid() must hold.
  std::int64_t gnss_ns(std::int64_t local_ns) const { return local_ns + offset_ns_; }
  /// Monotonic time at GNSS time gnss_ns.
  std::int64_t local_ns(std::int64_t gnss_ns) const { return gnss_ns - offset_ns_; }
  std::uint32_t frames() const { return frames_; }
  /// Frames refused as outliers (counting those that later confirmed a step).
  std::uint32_t rejected() const { return rejected_; }
  /// Steps of the time taken after kConfirmFrames agreeing frames.
  std::uint32_t steps() const { return steps_; }

 private:
  bool valid_ = false;
  std::int64_t offset_ns_ = 0;  ///< GNSS minus monotonic
  std::uint32_t frames_ = 0;
  std::uint32_t rejected_ = 0;
  std::uint32_t steps_ = 0;
  std::int64_t candidate_offset_ns_ = 0;
  int candidate_count_ = 0;
};

}  // namespace usv::fw
