// LoopTimer on a SimulatedClock: absolute deadlines (no drift), latency, overruns, skipped
// deadlines without a catch-up burst.
#include <gtest/gtest.h>

#include <cstdint>

#include "hal/loop_timer.hpp"
#include "hal/simulated_clock.hpp"

namespace usv::hal {
namespace {

constexpr std::int64_t kPeriodNs = 10'000'000;  // 10 ms

// Wakes a fixed time after each deadline, as a loaded kernel would.
class LateClock final : public Clock {
 public:
  explicit LateClock(std::int64_t lateness_ns) : lateness_ns_(lateness_ns) {}
  std::int64_t now_ns() const override { return inner.now_ns(); }
  void sleep_until_ns(std::int64_t deadline_ns) override {
    inner.sleep_until_ns(deadline_ns + lateness_ns_);
  }
  SimulatedClock inner;

 private:
  std::int64_t lateness_ns_;
};

TEST(LoopTimer, InvalidPeriodReturnsNoCycle) {
  SimulatedClock clock;
  LoopTimer timer(clock, 0);
  EXPECT_FALSE(timer.valid());
  LoopWake wake;
  EXPECT_FALSE(timer.wait_next(wake));
  EXPECT_EQ(clock.sleep_count(), 0U);
}

TEST(LoopTimer, WakesOnTheGridWithoutDrift) {
  SimulatedClock clock(5);
  LoopTimer timer(clock, kPeriodNs);
  for (std::int64_t n = 1; n <= 100; ++n) {
    LoopWake wake;
    ASSERT_TRUE(timer.wait_next(wake));
    EXPECT_EQ(wake.deadline_ns, 5 + n * kPeriodNs);
    EXPECT_EQ(clock.now_ns(), wake.deadline_ns);
    EXPECT_EQ(wake.latency_ns, 0);
    EXPECT_FALSE(wake.overrun);
    clock.advance_ns(3'000'000 + n * 1000);  // work that varies from cycle to cycle
  }
  EXPECT_EQ(timer.stats().cycles, 100U);
  EXPECT_EQ(timer.stats().overruns, 0U);
  EXPECT_EQ(timer.stats().missed_deadlines, 0U);
}

TEST(LoopTimer, RecordsWakeUpLatency) {
  LateClock clock(40'000);
  LoopTimer timer(clock, kPeriodNs);
  timer.start_at(kPeriodNs);
  LoopWake wake;
  for (int n = 0; n < 10; ++n) ASSERT_TRUE(timer.wait_next(wake));
  EXPECT_EQ(wake.latency_ns, 40'000);
  EXPECT_EQ(timer.stats().max_latency_ns, 40'000);
  EXPECT_EQ(timer.stats().total_latency_ns, 400'000);
  EXPECT_EQ(wake.deadline_ns, 10 * kPeriodNs);  // lateness does not shift the grid
  EXPECT_EQ(timer.stats().overruns, 0U);
}

TEST(LoopTimer, LateCycleRunsAtOnceAndKeepsThePhase) {
  SimulatedClock clock;
  LoopTimer timer(clock, kPeriodNs);
  timer.start_at(kPeriodNs);
  LoopWake wake;
  ASSERT_TRUE(timer.wait_next(wake));   // t = 10 ms
  clock.advance_ns(kPeriodNs + 4'000'000);  // work overruns into the next slot: t = 24 ms
  const std::uint64_t sleeps = clock.sleep_count();
  ASSERT_TRUE(timer.wait_next(wake));
  EXPECT_TRUE(wake.overrun);
  EXPECT_EQ(wake.missed, 0);
  EXPECT_EQ(wake.deadline_ns, 2 * kPeriodNs);
  EXPECT_EQ(wake.latency_ns, 4'000'000);
  EXPECT_EQ(clock.sleep_count(), sleeps);  // did not sleep
  ASSERT_TRUE(timer.wait_next(wake));
  EXPECT_FALSE(wake.overrun);
  EXPECT_EQ(wake.deadline_ns, 3 * kPeriodNs);
  EXPECT_EQ(clock.now_ns(), 3 * kPeriodNs);
  EXPECT_EQ(timer.stats().overruns, 1U);
}

TEST(LoopTimer, SkipsMissedDeadlinesInsteadOfBursting) {
  SimulatedClock clock;
  LoopTimer timer(clock, kPeriodNs);
  timer.start_at(kPeriodNs);
  LoopWake wake;
  ASSERT_TRUE(timer.wait_next(wake));  // t = 10 ms
  clock.advance_ns(35'000'000);        // t = 45 ms: deadlines 20, 30, 40 have all passed
  ASSERT_TRUE(timer.wait_next(wake));
  EXPECT_TRUE(wake.overrun);
  EXPECT_EQ(wake.missed, 2);             // 20 and 30 skipped; this cycle is the 40 ms one
  EXPECT_EQ(wake.deadline_ns, 4 * kPeriodNs);
  EXPECT_EQ(wake.latency_ns, 5'000'000);
  // The next cycle waits for 50 ms: one late cycle, not three back to back.
  ASSERT_TRUE(timer.wait_next(wake));
  EXPECT_FALSE(wake.overrun);
  EXPECT_EQ(wake.deadline_ns, 5 * kPeriodNs);
  EXPECT_EQ(clock.now_ns(), 5 * kPeriodNs);
  EXPECT_EQ(timer.stats().overruns, 1U);
  EXPECT_EQ(timer.stats().missed_deadlines, 2U);
  EXPECT_EQ(timer.stats().cycles, 3U);
}

TEST(LoopTimer, CountsEveryOverrunOverALongRun) {
  SimulatedClock clock;
  LoopTimer timer(clock, kPeriodNs);
  LoopWake wake;
  std::uint64_t expected_overruns = 0;
  std::uint64_t expected_missed = 0;
  for (int n = 0; n < 1000; ++n) {
    ASSERT_TRUE(timer.wait_next(wake));
    // Every 10th cycle takes 2.5 periods: late by 1.5 periods, so one deadline skipped.
    if (n % 10 == 9) {
      clock.advance_ns(25'000'000);
      ++expected_overruns;
      ++expected_missed;
    } else {
      clock.advance_ns(1'000'000);
    }
  }
  ASSERT_TRUE(timer.wait_next(wake));
  EXPECT_EQ(timer.stats().overruns, expected_overruns);
  EXPECT_EQ(timer.stats().missed_deadlines, expected_missed);
  EXPECT_EQ((wake.deadline_ns - kPeriodNs) % kPeriodNs, 0);  // still on the grid
}

}  // namespace
}  // namespace usv::hal
