#pragma once
// Status of one vessel's controller (proprietary single frame kPgnControllerStatus).
#include <cstdint>
#include <optional>

namespace usv::can {

// The values of both enumerations go on the wire (docs/can.md, usv.dbc): pinned, never
// renumbered (tests/can/test_status_codec.cpp checks them against usv.dbc).
enum class ControllerMode : std::uint8_t { kStartup = 0, kTracking = 1, kFailsafe = 2, kStopped = 3 };

enum class FailsafeReason : std::uint8_t {
  kNone = 0,
  kPositionStale = 1,
  kAttitudeStale = 2,
  kRateOfTurnStale = 3,
  kSpeedStale = 4,
  kRollRateStale = 5,
  kSensorNotFinite = 6,
  kSensorOutOfRange = 7,
  kLeaderStale = 8,
  kLeaderInvalid = 9,
  kBusDown = 10,
  kEstimatorUninitialized = 11,  ///< the onboard estimator has no estimate yet (docs/estimation.md)
  kPositionUncertain = 12,       ///< its position 1-sigma is above estimator.position_sigma_limit_m
};
inline constexpr std::uint8_t kFailsafeReasonCount = 13;
static_assert(static_cast<std::uint8_t>(FailsafeReason::kPositionUncertain) + 1 == kFailsafeReasonCount,
              "kFailsafeReasonCount is one past the last reason");

const char* to_string(ControllerMode mode);
const char* to_string(FailsafeReason reason);

struct ControllerStatus {
  ControllerMode mode = ControllerMode::kStartup;
  FailsafeReason reason = FailsafeReason::kNone;
  std::uint8_t solver_status = 0;
  std::uint8_t solver_iterations = 0;
  bool fallback = false;                // terminal (LQR) law applied this step
  std::optional<double> step_time_s;    // 0 .. 0.65532 s, 10 us steps
  std::uint16_t overrun_count = 0;      // sent modulo 256 (rolling counter)
};

}  // namespace usv::can
