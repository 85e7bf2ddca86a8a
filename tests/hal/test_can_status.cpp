// Names of the CAN bus statuses (hal/core): logs and telemetry print them.
#include <gtest/gtest.h>

#include "hal/can_bus.hpp"

namespace usv::hal {
namespace {

TEST(CanStatusNames, EveryStatusHasItsWordAndOthersAreUnknown) {
  EXPECT_STREQ(to_string(CanStatus::kOk), "ok");
  EXPECT_STREQ(to_string(CanStatus::kEmpty), "empty");
  EXPECT_STREQ(to_string(CanStatus::kBusy), "busy");
  EXPECT_STREQ(to_string(CanStatus::kDown), "down");
  EXPECT_STREQ(to_string(CanStatus::kError), "error");
  EXPECT_STREQ(to_string(static_cast<CanStatus>(99)), "unknown");  // a corrupted value still prints
}

}  // namespace
}  // namespace usv::hal
