#pragma once
// A clock that only moves when told to: lock-step simulation and deterministic tests.
#include <cstdint>

#include "hal/clock.hpp"

namespace usv::hal {

class SimulatedClock final : public Clock {
 public:
  explicit SimulatedClock(std::int64_t start_ns = 0) : now_ns_(start_ns) {}

  std::int64_t now_ns() const override { return now_ns_; }
  // Jumps forward to the deadline when it is later; never moves time backwards.
  void sleep_until_ns(std::int64_t deadline_ns) override;

  // Sets the time outright, backwards too: that restarts a run (a fresh scenario at t = 0).
  // Nothing else moves the clock back.
  void set_ns(std::int64_t time_ns) { now_ns_ = time_ns; }
  // False (time unchanged) for a negative step or one that would overflow.
  bool advance_ns(std::int64_t delta_ns);

  // sleep_until_ns() calls, whether or not they moved time.
  std::uint64_t sleep_count() const { return sleep_count_; }

 private:
  std::int64_t now_ns_;
  std::uint64_t sleep_count_ = 0;
};

}  // namespace usv::hal
