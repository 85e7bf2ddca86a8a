#pragma once
/// The vessel's mode: start-up until every input is usable, tracking, and failsafe (zero thrust
/// and moments) from the first problem until usable data has been back for the hold time.
#include <cstdint>

#include "can/status_messages.hpp"

namespace usv::fw {

class FailsafeMonitor {
 public:
  explicit FailsafeMonitor(double hold_s) : hold_ns_(static_cast<std::int64_t>(hold_s * 1e9)) {}

  /// Feeds this cycle's problem (kNone when every input is usable). True when the controller must
  /// restart from scratch this cycle (entering tracking: no warm start, references re-initialized).
  bool update(can::FailsafeReason problem, std::int64_t now_ns);

  can::ControllerMode mode() const { return mode_; }
  bool tracking() const { return mode_ == can::ControllerMode::kTracking; }
  /// While in failsafe, the latest problem seen (kept during the hold time).
  can::FailsafeReason reason() const { return reason_; }
  std::uint32_t entries() const { return entries_; }

 private:
  std::int64_t hold_ns_;
  can::ControllerMode mode_ = can::ControllerMode::kStartup;
  can::FailsafeReason reason_ = can::FailsafeReason::kNone;
  bool healthy_ = false;
  std::int64_t healthy_since_ns_ = 0;
  std::uint32_t entries_ = 0;
};

}  // namespace usv::fw
