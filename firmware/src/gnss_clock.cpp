#include "gnss_clock.hpp"

namespace usv::fw {

bool GnssClock::on_system_time(const can::SystemTime& msg, std::int64_t rx_ns) {
  std::int64_t gnss = 0;
  if (can::system_time_to_unix_ns(msg, gnss) != can::CodecStatus::kOk) return false;
  offset_ns_ = gnss - rx_ns;
  valid_ = true;
  ++frames_;
  return true;
}

}  // namespace usv::fw
