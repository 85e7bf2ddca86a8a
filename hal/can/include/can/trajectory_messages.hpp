#pragma once
// The leader's assumed trajectory (proprietary fast-packet kPgnLeaderTrajectory, <= 211 bytes).
#include <array>
#include <cstdint>

namespace usv::can {

inline constexpr int kTrajectoryMaxPoints = 11;

struct TrajectoryPoint {
  double x_m = 0, y_m = 0;                                  // local north, east
  double vx_mps = 0, vy_mps = 0, ax_mps2 = 0, ay_mps2 = 0;  // earth-frame velocity, acceleration
  double heading_rad = 0, heading_rate_radps = 0, heading_accel_radps2 = 0;
};

struct LeaderTrajectory {
  std::uint32_t time_ms = 0;     // time of point 0 (sender's clock)
  std::uint8_t stride_steps = 1; // control periods between points
  std::uint8_t flags = 0;
  std::uint8_t count = 0;        // 0 .. kTrajectoryMaxPoints
  std::array<TrajectoryPoint, kTrajectoryMaxPoints> points{};
};

// Payload bytes for `count` points: 9 + 22 for point 0 + 18 per further point.
constexpr std::size_t trajectory_payload_bytes(std::uint8_t count) {
  return count == 0 ? 9u : 9u + 22u + 18u * (count - 1u);
}

}  // namespace usv::can
