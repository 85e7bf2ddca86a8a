#pragma once
// Fixed-rate loop on absolute deadlines (start + n * period) over any Clock, so the period does
// not drift with the work done in each cycle. A late cycle runs at once; a cycle late by more
// than a period skips the deadlines it missed rather than running a burst of catch-up cycles.
#include <cstdint>

#include "hal/clock.hpp"

namespace usv::hal {

struct LoopWake {
  std::int64_t deadline_ns = 0;  // the deadline this cycle belongs to
  std::int64_t wake_ns = 0;      // clock time when wait_next() returned
  std::int64_t latency_ns = 0;   // wake_ns - deadline_ns (>= 0 unless the clock misbehaves)
  std::int64_t missed = 0;       // deadlines skipped just before this one
  bool overrun = false;          // the deadline had passed before wait_next() was called
};

struct LoopTimerStats {
  std::uint64_t cycles = 0;            // wait_next() calls that returned a cycle
  std::uint64_t overruns = 0;          // cycles whose deadline had passed on entry
  std::uint64_t missed_deadlines = 0;  // deadlines skipped altogether
  std::int64_t last_latency_ns = 0;
  std::int64_t max_latency_ns = 0;
  std::int64_t total_latency_ns = 0;   // for the mean: total / cycles
};

class LoopTimer {
 public:
  // A period_ns <= 0 makes the timer invalid: wait_next() then returns at once with no cycle.
  LoopTimer(Clock& clock, std::int64_t period_ns) : clock_(clock), period_ns_(period_ns) {}

  bool valid() const { return period_ns_ > 0; }
  std::int64_t period_ns() const { return period_ns_; }
  std::int64_t next_deadline_ns() const { return next_deadline_ns_; }
  const LoopTimerStats& stats() const { return stats_; }

  // First deadline one period from now (wait_next() calls this itself when not started).
  void start() { start_at(clock_.now_ns() + period_ns_); }
  void start_at(std::int64_t first_deadline_ns) {
    next_deadline_ns_ = first_deadline_ns;
    started_ = true;
  }

  // Sleeps to the next deadline; false (and `wake` untouched) when the timer is invalid.
  bool wait_next(LoopWake& wake) {
    if (!valid()) return false;
    if (!started_) start();
    LoopWake result;
    const std::int64_t entry_ns = clock_.now_ns();
    if (entry_ns > next_deadline_ns_) {
      result.overrun = true;
      // Whole periods late: jump to the latest deadline not after now, run once.
      result.missed = (entry_ns - next_deadline_ns_) / period_ns_;
      next_deadline_ns_ += result.missed * period_ns_;
    } else {
      clock_.sleep_until_ns(next_deadline_ns_);
    }
    result.deadline_ns = next_deadline_ns_;
    result.wake_ns = result.overrun ? entry_ns : clock_.now_ns();
    result.latency_ns = result.wake_ns - result.deadline_ns;
    next_deadline_ns_ += period_ns_;
    record(result);
    wake = result;
    return true;
  }

 private:
  void record(const LoopWake& wake) {
    ++stats_.cycles;
    if (wake.overrun) ++stats_.overruns;
    stats_.missed_deadlines += static_cast<std::uint64_t>(wake.missed);
    stats_.last_latency_ns = wake.latency_ns;
    if (wake.latency_ns > stats_.max_latency_ns) stats_.max_latency_ns = wake.latency_ns;
    stats_.total_latency_ns += wake.latency_ns;
  }

  Clock& clock_;
  std::int64_t period_ns_;
  std::int64_t next_deadline_ns_ = 0;
  bool started_ = false;
  LoopTimerStats stats_;
};

}  // namespace usv::hal
