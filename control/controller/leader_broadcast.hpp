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

/// How far a broadcast may depart from what the previous one predicted (broadcasts_consistent).
struct BroadcastContinuity {
  double time_tolerance_s = 0.5;      ///< |time - (previous time + elapsed)|
  double position_tolerance_m = 3.0;  ///< |point 0 - previous broadcast at that time|
};

/// True when `later`, received elapsed_s after `earlier`, continues it: its time advanced by the
/// elapsed time, and its first point lies where `earlier` put the leader at that time (checked
/// while that time is inside earlier's horizon). A follower that took one corrupted broadcast
/// would otherwise start a transition to a slot tens of metres off and follow it for a minute
/// (the soak, docs/firmware.md).
bool broadcasts_consistent(const LeaderBroadcast& earlier, const LeaderBroadcast& later, double period_s,
                           double elapsed_s, const BroadcastContinuity& tolerance = {});

}  // namespace usv::ctl
