#pragma once
/// The two messages of the fleet link (docs/link.md, "Datagrams"): the leader's assumed
/// trajectory and every vessel's state beacon. Plain structs: hal/ does not include control/, the
/// firmware converts ctl::LeaderBroadcast to and from LeaderTrajectory.
#include <array>
#include <cstdint>

namespace usv::link {

/// Points of a leader trajectory; equals ctl::kBroadcastMaxPoints (the integration checks it).
inline constexpr int kTrajectoryMaxPoints = 11;
/// Predicted positions of a state beacon (a horizon of up to 20 steps plus its end, or a stride).
inline constexpr int kBeaconMaxPoints = 21;
/// Vessel ids 0..8: the leader (0 by convention, configurable) and up to eight followers.
inline constexpr int kMaxVessels = 9;

/// One pose of the leader's assumed trajectory, in the fleet's local frame (x north, y east;
/// velocities and accelerations earth-frame north/east components), as ctl::BroadcastPoint.
struct TrajectoryPoint {
  double x_m = 0.0, y_m = 0.0;
  double vx_mps = 0.0, vy_mps = 0.0;
  double ax_mps2 = 0.0, ay_mps2 = 0.0;
  double heading_rad = 0.0, heading_rate_radps = 0.0, heading_accel_radps2 = 0.0;
};

/// The content of ctl::LeaderBroadcast.
struct LeaderTrajectory {
  double time_s = 0.0;   ///< mission time of point 0 (sent exactly, binary64)
  int stride_steps = 1;  ///< control periods between points, 1..255
  int count = 0;         ///< valid points, 0..kTrajectoryMaxPoints
  std::array<TrajectoryPoint, kTrajectoryMaxPoints> points{};
};

/// What a vessel's controller is doing; the values are pinned (they cross the air).
enum class VesselMode : std::uint8_t {
  kTracking = 0,  ///< following its reference normally
  kFailsafe = 1,  ///< zero thrust, centred rudder (firmware failsafe)
  kDegraded = 2,  ///< running, but on a fallback (terminal law, stale neighbours, ...)
};
inline constexpr std::uint8_t kVesselModeCount = 3;

/// A predicted position in the local frame.
struct PredictedPosition {
  double x_m = 0.0, y_m = 0.0;
};

/// Every vessel's state beacon: where it is, how it moves, and where it expects to be.
struct StateBeacon {
  double x_m = 0.0, y_m = 0.0;        ///< local frame, north / east
  double vx_mps = 0.0, vy_mps = 0.0;  ///< earth-frame velocity, north / east components
  double heading_rad = 0.0;           ///< clockwise from north; wrapped into [0, 2 pi) on encode
  VesselMode mode = VesselMode::kTracking;
  double stride_s = 0.1;              ///< time between predicted points, 0.001 .. 65.535 s
  int count = 0;                      ///< valid predicted points, 0..kBeaconMaxPoints
  /// points[i]: the predicted position (i + 1) * stride_s after the datagram's send time.
  std::array<PredictedPosition, kBeaconMaxPoints> points{};
};

}  // namespace usv::link
