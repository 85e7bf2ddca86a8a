#include "hal/simulated_clock.hpp"

#include <limits>

namespace usv::hal {

void SimulatedClock::sleep_until_ns(std::int64_t deadline_ns) {
  ++sleep_count_;
  if (deadline_ns > now_ns_) now_ns_ = deadline_ns;
}

bool SimulatedClock::advance_ns(std::int64_t delta_ns) {
  if (delta_ns < 0 || now_ns_ > std::numeric_limits<std::int64_t>::max() - delta_ns) return false;
  now_ns_ += delta_ns;
  return true;
}

}  // namespace usv::hal
