#pragma once
// Status of one vessel's controller (proprietary single frame kPgnControllerStatus).
#include <cstdint>
#include <optional>

namespace usv::can {

enum class ControllerMode : std::uint8_t { kStartup = 0, kTracking = 1, kFailsafe = 2, kStopped = 3 };

enum class FailsafeReason : std::uint8_t {
  kNone = 0,
  kPositionStale,
  kAttitudeStale,
  kRateOfTurnStale,
  kSpeedStale,
  kRollRateStale,
  kSensorNotFinite,
  kSensorOutOfRange,
  kLeaderStale,
  kLeaderInvalid,
  kBusDown,
};
inline constexpr std::uint8_t kFailsafeReasonCount = 11;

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
