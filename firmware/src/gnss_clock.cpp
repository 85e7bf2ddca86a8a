#include "gnss_clock.hpp"

namespace usv::fw {

namespace {
std::int64_t distance_ns(std::int64_t a, std::int64_t b) { return a > b ? a - b : b - a; }
}  // namespace

bool GnssClock::on_system_time(const can::SystemTime& msg, std::int64_t rx_ns) {
  std::int64_t gnss = 0;
  if (can::system_time_to_unix_ns(msg, gnss) != can::CodecStatus::kOk) return false;
  const std::int64_t offset = gnss - rx_ns;
  if (valid_ && distance_ns(offset, offset_ns_) > kMaxStepNs) {
    // An outlier (a corrupted frame), or the receiver's time really stepped: taken only when
    // kConfirmFrames frames in a row agree on the new offset.
    ++rejected_;
    if (candidate_count_ > 0 && distance_ns(offset, candidate_offset_ns_) <= kMaxStepNs) {
      ++candidate_count_;
    } else {
      candidate_offset_ns_ = offset;
      candidate_count_ = 1;
    }
    if (candidate_count_ < kConfirmFrames) return false;
    ++steps_;
  }
  candidate_count_ = 0;
  offset_ns_ = offset;
  valid_ = true;
  ++frames_;
  return true;
}

}  // namespace usv::fw
