#pragma once
// Monotonic time for the fixed-rate loop; a simulated implementation drives lock-step runs.
#include <cstdint>

namespace usv::hal {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual std::int64_t now_ns() const = 0;
  // Sleeps until the absolute deadline on this clock (returns at once if it has passed).
  virtual void sleep_until_ns(std::int64_t deadline_ns) = 0;

 protected:
  // Copies only as a whole implementation, never sliced to the interface.
  Clock() = default;
  Clock(const Clock&) = default;
  Clock& operator=(const Clock&) = default;
  Clock(Clock&&) = default;
  Clock& operator=(Clock&&) = default;
};

}  // namespace usv::hal
