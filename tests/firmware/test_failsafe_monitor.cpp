#include <gtest/gtest.h>

#include "failsafe_monitor.hpp"

namespace usv::fw {
namespace {

using can::ControllerMode;
using can::FailsafeReason;
constexpr std::int64_t kMs = 1000000;

TEST(FailsafeMonitor, StartsTrackingAtTheFirstUsableCycleWithoutCountingAFailsafe) {
  FailsafeMonitor m(1.0);
  EXPECT_FALSE(m.update(FailsafeReason::kPositionStale, 0));
  EXPECT_EQ(m.mode(), ControllerMode::kStartup);
  EXPECT_TRUE(m.update(FailsafeReason::kNone, 100 * kMs));
  EXPECT_EQ(m.mode(), ControllerMode::kTracking);
  EXPECT_EQ(m.entries(), 0u);
}

TEST(FailsafeMonitor, HoldsFailsafeUntilDataHasBeenBackForTheHoldTime) {
  FailsafeMonitor m(1.0);
  m.update(FailsafeReason::kNone, 0);
  EXPECT_FALSE(m.update(FailsafeReason::kAttitudeStale, 100 * kMs));
  EXPECT_EQ(m.mode(), ControllerMode::kFailsafe);
  EXPECT_EQ(m.reason(), FailsafeReason::kAttitudeStale);
  EXPECT_EQ(m.entries(), 1u);
  EXPECT_FALSE(m.update(FailsafeReason::kNone, 200 * kMs));  // healthy from 200 ms
  EXPECT_FALSE(m.update(FailsafeReason::kNone, 1100 * kMs));
  EXPECT_EQ(m.reason(), FailsafeReason::kAttitudeStale);     // kept while holding
  EXPECT_FALSE(m.update(FailsafeReason::kSensorNotFinite, 1150 * kMs));  // the hold restarts
  EXPECT_EQ(m.reason(), FailsafeReason::kSensorNotFinite);
  EXPECT_FALSE(m.update(FailsafeReason::kNone, 1200 * kMs));
  EXPECT_FALSE(m.update(FailsafeReason::kNone, 2100 * kMs));
  EXPECT_TRUE(m.update(FailsafeReason::kNone, 2200 * kMs));  // 1 s after 1200 ms: restart
  EXPECT_EQ(m.mode(), ControllerMode::kTracking);
  EXPECT_EQ(m.reason(), FailsafeReason::kNone);
  EXPECT_EQ(m.entries(), 1u);
}

}  // namespace
}  // namespace usv::fw
