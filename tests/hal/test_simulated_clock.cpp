// SimulatedClock: moves only when told, never backwards, counts sleeps.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "hal/simulated_clock.hpp"

namespace usv::hal {
namespace {

TEST(SimulatedClock, StartsWhereToldAndAdvances) {
  SimulatedClock clock(1000);
  EXPECT_EQ(clock.now_ns(), 1000);
  EXPECT_TRUE(clock.advance_ns(500));
  EXPECT_EQ(clock.now_ns(), 1500);
  clock.set_ns(4000);
  EXPECT_EQ(clock.now_ns(), 4000);
}

TEST(SimulatedClock, SetNsRestartsARun) {
  SimulatedClock clock(5000);
  clock.set_ns(0);  // explicit restart is the one way back
  EXPECT_EQ(clock.now_ns(), 0);
}

TEST(SimulatedClock, AdvanceNeverGoesBackwards) {
  SimulatedClock clock(100);
  EXPECT_FALSE(clock.advance_ns(-1));
  EXPECT_EQ(clock.now_ns(), 100);
  EXPECT_FALSE(clock.advance_ns(std::numeric_limits<std::int64_t>::max()));
  EXPECT_EQ(clock.now_ns(), 100);
}

TEST(SimulatedClock, SleepMovesForwardOnlyAndIsCounted) {
  SimulatedClock clock;
  clock.sleep_until_ns(250);
  EXPECT_EQ(clock.now_ns(), 250);
  clock.sleep_until_ns(100);  // already passed: no change
  EXPECT_EQ(clock.now_ns(), 250);
  clock.sleep_until_ns(250);
  EXPECT_EQ(clock.now_ns(), 250);
  EXPECT_EQ(clock.sleep_count(), 3U);
}

TEST(SimulatedClock, IsMonotonicOverManyOperations) {
  SimulatedClock clock;
  std::int64_t previous = clock.now_ns();
  for (std::int64_t i = 0; i < 1000; ++i) {
    // A mix of forward, backward and equal requests (set_ns, the explicit restart, aside).
    switch (i % 4) {
      case 0: clock.advance_ns(i); break;
      case 1: clock.advance_ns(-5); break;
      case 2: clock.sleep_until_ns(previous - i); break;
      default: clock.sleep_until_ns(previous + 3); break;
    }
    EXPECT_GE(clock.now_ns(), previous);
    previous = clock.now_ns();
  }
}

}  // namespace
}  // namespace usv::hal
