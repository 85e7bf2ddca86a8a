#include "failsafe_monitor.hpp"

namespace usv::fw {

using can::ControllerMode;
using can::FailsafeReason;

bool FailsafeMonitor::update(FailsafeReason problem, std::int64_t now_ns) {
  const bool ok = problem == FailsafeReason::kNone;
  switch (mode_) {
    case ControllerMode::kStartup:
      // Nothing was commanded yet, so there is nothing to hold back: start at the first usable cycle.
      if (ok) {
        mode_ = ControllerMode::kTracking;
        return true;
      }
      return false;
    case ControllerMode::kTracking:
      if (ok) return false;
      mode_ = ControllerMode::kFailsafe;
      reason_ = problem;
      healthy_ = false;
      ++entries_;
      return false;
    case ControllerMode::kFailsafe:
      if (!ok) {
        reason_ = problem;
        healthy_ = false;
        return false;
      }
      if (!healthy_) {
        healthy_ = true;
        healthy_since_ns_ = now_ns;
      }
      if (now_ns - healthy_since_ns_ >= hold_ns_) {
        mode_ = ControllerMode::kTracking;
        reason_ = FailsafeReason::kNone;
        return true;
      }
      return false;
    case ControllerMode::kStopped:
      return false;
  }
  return false;
}

}  // namespace usv::fw
