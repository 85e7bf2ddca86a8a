#pragma once
// Command messages: the generalized-force command (ours) and the standard actuator PGNs.
#include <cstdint>
#include <optional>

namespace usv::can {

// 128006 command timeout: 0.005 s per bit (canboat's "Command Timeout", RangeMax 1.26 s); u8 with the
// top three raw values reserved, so raw 0..252 -> 0 .. 1.26 s. Anything else encodes to kOutOfRange.
inline constexpr double kThrusterTimeoutResolutionS = 0.005;
inline constexpr double kThrusterTimeoutMaxS = 252 * kThrusterTimeoutResolutionS;  // 1.26 s

// Proprietary single (kPgnForceCommand). Surge force, roll and yaw moments in body axes.
struct ForceCommand {
  std::uint8_t sequence = 0;     // sent modulo 64 (6 bits)
  std::optional<double> tau_u_n;  // 0 .. 81.98 N representable (limits of use 0 .. 50 N)
  std::optional<double> tau_p_nm; // -16.384 .. 16.376 N m representable (use +-10 N m)
  std::optional<double> tau_r_nm; // same as tau_p_nm
};

// 127245 Rudder. Angle positive = trailing edge to port = bow turns to starboard (clockwise).
struct RudderOrder {
  std::uint8_t instance = 0;
  std::uint8_t direction_order = 0;  // 3 bits, 0..7
  std::optional<double> angle_order_rad, position_rad;
};

// 128006 Thruster Control Status, canboat's field layout.
struct ThrusterControl {
  std::uint8_t sid = 255;
  std::uint8_t identifier = 0;
  std::uint8_t direction = 0;  // 4 bits: 0 off, 1 ready, 2 to port, 3 to starboard
  bool power_enable = false;
  bool retract = false;                       // true -> 2 "retract", false -> 0 "off"
  std::optional<double> speed_percent;        // 0 .. 100 %, 1 % steps
  std::uint8_t events = 0;                    // bit field, sent as is
  std::optional<double> command_timeout_s;    // 0 .. 1.26 s, 5 ms steps (rounded to nearest)
  std::optional<double> azimuth_rad;          // 0 .. 6.5532 rad, 1e-4 rad steps
};

}  // namespace usv::can
