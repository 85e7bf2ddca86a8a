#include "hal/monotonic_clock.hpp"

#include <cerrno>
#include <ctime>

namespace usv::hal {
namespace {

constexpr std::int64_t kNsPerSecond = 1'000'000'000;

}  // namespace

std::int64_t MonotonicClock::now_ns() const {
  timespec now{};
  // Cannot fail for CLOCK_MONOTONIC with a valid pointer; 0 would show it if it ever did.
  if (clock_gettime(CLOCK_MONOTONIC, &now) != 0) return 0;
  return static_cast<std::int64_t>(now.tv_sec) * kNsPerSecond + now.tv_nsec;
}

void MonotonicClock::sleep_until_ns(std::int64_t deadline_ns) {
  if (deadline_ns <= 0) return;  // before boot: long passed
  timespec deadline{};
  deadline.tv_sec = static_cast<time_t>(deadline_ns / kNsPerSecond);
  deadline.tv_nsec = static_cast<long>(deadline_ns % kNsPerSecond);
  for (int attempt = 0; attempt <= kMaxInterruptedRetries; ++attempt) {
    // Returns the error number itself; errno is not set.
    const int result = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr);
    if (result == 0) return;
    if (result != EINTR) {
      last_error_ = result;
      return;
    }
    ++interrupted_sleeps_;
  }
  last_error_ = EINTR;
}

}  // namespace usv::hal
