#pragma once
// CLOCK_MONOTONIC: never set, never jumps, the clock the firmware loop and SocketCAN share.
#include <cstdint>

#include "hal/clock.hpp"

namespace usv::hal {

class MonotonicClock final : public Clock {
 public:
  // Bound on retries of one sleep interrupted by signals; the deadline is absolute, so a retry
  // loses nothing, and the bound keeps a signal storm from pinning the loop here.
  static constexpr int kMaxInterruptedRetries = 1000;

  std::int64_t now_ns() const override;
  // clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME): returns at once for a past deadline.
  void sleep_until_ns(std::int64_t deadline_ns) override;

  // The interface returns nothing, so failures are kept here: the error number of the last
  // failed sleep (0: none), and how many sleeps were interrupted by a signal.
  int last_error() const { return last_error_; }
  std::uint64_t interrupted_sleeps() const { return interrupted_sleeps_; }

 private:
  int last_error_ = 0;
  std::uint64_t interrupted_sleeps_ = 0;
};

}  // namespace usv::hal
