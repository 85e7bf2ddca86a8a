// MonotonicClock: advances, never goes back, never wakes early, survives signals.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/time.h>

#include <cstdint>

#include "hal/loop_timer.hpp"
#include "hal/monotonic_clock.hpp"

namespace usv::hal {
namespace {

TEST(MonotonicClock, AdvancesAndNeverGoesBack) {
  MonotonicClock clock;
  const std::int64_t start = clock.now_ns();
  EXPECT_GT(start, 0);
  std::int64_t previous = start;
  for (int i = 0; i < 100'000; ++i) {
    const std::int64_t now = clock.now_ns();
    ASSERT_GE(now, previous);
    previous = now;
  }
  clock.sleep_until_ns(clock.now_ns() + 1'000'000);
  EXPECT_GT(clock.now_ns(), start);
}

TEST(MonotonicClock, SleepDoesNotReturnEarly) {
  MonotonicClock clock;
  for (int i = 0; i < 20; ++i) {
    const std::int64_t deadline = clock.now_ns() + 2'000'000 + i * 100'000;
    clock.sleep_until_ns(deadline);
    EXPECT_GE(clock.now_ns(), deadline);
  }
  EXPECT_EQ(clock.last_error(), 0);
}

TEST(MonotonicClock, PastDeadlineReturnsAtOnce) {
  MonotonicClock clock;
  const std::int64_t before = clock.now_ns();
  clock.sleep_until_ns(before - 1'000'000'000);
  clock.sleep_until_ns(-5);
  // Generous bound: only "did not sleep for a second" matters.
  EXPECT_LT(clock.now_ns() - before, 500'000'000);
  EXPECT_EQ(clock.last_error(), 0);
}

void ignore_signal(int) {}

TEST(MonotonicClock, RetriesWhenInterruptedBySignals) {
  // A handler without SA_RESTART makes clock_nanosleep return EINTR on every tick.
  struct sigaction action {};
  action.sa_handler = &ignore_signal;
  sigemptyset(&action.sa_mask);
  struct sigaction previous {};
  ASSERT_EQ(sigaction(SIGALRM, &action, &previous), 0);
  itimerval ticks{};
  ticks.it_interval.tv_usec = 2'000;
  ticks.it_value.tv_usec = 2'000;
  ASSERT_EQ(setitimer(ITIMER_REAL, &ticks, nullptr), 0);

  MonotonicClock clock;
  const std::int64_t deadline = clock.now_ns() + 50'000'000;
  clock.sleep_until_ns(deadline);
  const std::int64_t woke = clock.now_ns();

  itimerval off{};
  setitimer(ITIMER_REAL, &off, nullptr);
  sigaction(SIGALRM, &previous, nullptr);
  EXPECT_GE(woke, deadline);
  EXPECT_GT(clock.interrupted_sleeps(), 0U);
  EXPECT_EQ(clock.last_error(), 0);
}

TEST(MonotonicClock, DrivesALoopTimer) {
  MonotonicClock clock;
  LoopTimer timer(clock, 1'000'000);
  LoopWake wake;
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(timer.wait_next(wake));
    EXPECT_GE(wake.latency_ns, 0);
    EXPECT_GE(wake.wake_ns, wake.deadline_ns);
  }
  // Overruns may happen on a loaded machine; the count is all that is asserted.
  EXPECT_EQ(timer.stats().cycles, 20U);
  EXPECT_LE(timer.stats().overruns, timer.stats().cycles);
}

}  // namespace
}  // namespace usv::hal
