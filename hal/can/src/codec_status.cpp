// Names of the codec's enumerations for logs and telemetry.
#include "can/codec_status.hpp"
#include "can/status_messages.hpp"

namespace usv::can {

const char* to_string(CodecStatus status) {
  switch (status) {
    case CodecStatus::kOk: return "ok";
    case CodecStatus::kWrongPgn: return "wrong_pgn";
    case CodecStatus::kBadLength: return "bad_length";
    case CodecStatus::kBadHeader: return "bad_header";
    case CodecStatus::kOutOfRange: return "out_of_range";
    case CodecStatus::kNotFinite: return "not_finite";
    case CodecStatus::kIncomplete: return "incomplete";
    case CodecStatus::kBufferFull: return "buffer_full";
    case CodecStatus::kSequenceError: return "sequence_error";
  }
  return "unknown";
}

const char* to_string(ControllerMode mode) {
  switch (mode) {
    case ControllerMode::kStartup: return "startup";
    case ControllerMode::kTracking: return "tracking";
    case ControllerMode::kFailsafe: return "failsafe";
    case ControllerMode::kStopped: return "stopped";
  }
  return "unknown";
}

const char* to_string(FailsafeReason reason) {
  switch (reason) {
    case FailsafeReason::kNone: return "none";
    case FailsafeReason::kPositionStale: return "position_stale";
    case FailsafeReason::kAttitudeStale: return "attitude_stale";
    case FailsafeReason::kRateOfTurnStale: return "rate_of_turn_stale";
    case FailsafeReason::kSpeedStale: return "speed_stale";
    case FailsafeReason::kRollRateStale: return "roll_rate_stale";
    case FailsafeReason::kSensorNotFinite: return "sensor_not_finite";
    case FailsafeReason::kSensorOutOfRange: return "sensor_out_of_range";
    case FailsafeReason::kLeaderStale: return "leader_stale";
    case FailsafeReason::kLeaderInvalid: return "leader_invalid";
    case FailsafeReason::kBusDown: return "bus_down";
    case FailsafeReason::kEstimatorUninitialized: return "estimator_uninitialized";
    case FailsafeReason::kPositionUncertain: return "position_uncertain";
  }
  return "unknown";
}

}  // namespace usv::can
