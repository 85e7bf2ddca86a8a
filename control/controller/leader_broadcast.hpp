#pragma once
/// The leader's assumed trajectory as it crosses the bus (Eq. 5-6): the leader's pose (position,
/// velocity, acceleration, and the heading that rotates the offsets with its two derivatives) at
/// every `stride_steps`-th step of its horizon. Followers evaluate it at any time by quintic
/// Hermite interpolation, so the offline simulator and the firmware compute the same references.
#include <array>

#include "formation/formation_geometry.hpp"

namespace usv::ctl {

/// Points a broadcast carries: fits one NMEA 2000 fast-packet (docs/can.md).
inline constexpr int kBroadcastMaxPoints = 11;

struct BroadcastPoint {
  double x_m = 0.0, y_m = 0.0;
  double vx_mps = 0.0, vy_mps = 0.0;
  double ax_mps2 = 0.0, ay_mps2 = 0.0;
  double heading_rad = 0.0, heading_rate_radps = 0.0, heading_accel_radps2 = 0.0;
};

struct LeaderBroadcast {
  double time_s = 0.0;   ///< mission time of point 0
  int stride_steps = 1;  ///< control periods between points
  int count = 0;         ///< valid points
  std::array<BroadcastPoint, kBroadcastMaxPoints> points{};
};

/// Smallest stride that fits a horizon of np steps into kBroadcastMaxPoints points.
constexpr int broadcast_stride(int np) { return (np + kBroadcastMaxPoints - 2) / (kBroadcastMaxPoints - 1); }

BroadcastPoint point_of(const LeaderPose& pose);

/// The pose at mission time t_s: interpolated between points; before the first point or after
/// the last, extrapolated with constant acceleration (a follower may hold a broadcast one period
/// old). Jerk is left zero, as the leader's own poses have none.
LeaderPose pose_at(const LeaderBroadcast& broadcast, double period_s, double t_s);

/// True when the broadcast is usable: 2..kBroadcastMaxPoints points, stride >= 1, all finite.
bool broadcast_valid(const LeaderBroadcast& broadcast);

}  // namespace usv::ctl
