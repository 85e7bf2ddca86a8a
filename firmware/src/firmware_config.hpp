#pragma once
/// One vessel's firmware configuration (docs/firmware.md); read once at start-up.
#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "common/input_bounds.hpp"
#include "controller/controller_settings.hpp"
#include "controller/vessel_controller.hpp"
#include "observer/disturbance_observer.hpp"

namespace usv::fw {

inline constexpr int kMaxVessel = static_cast<int>(bounds::kVessel.max);  ///< vessel 0 leads, 1 .. 8 follow

/// Receive timeouts: a required input older than this puts the vessel in failsafe.
struct SensorTimeouts {
  double position_s = 0.35;
  double attitude_s = 0.35;
  double rate_of_turn_s = 0.35;
  double speed_s = 0.35;
  double roll_rate_s = 0.35;
  double leader_s = 1.0;  ///< followers: the leader's broadcast trajectory
};

/// NMEA 2000 source addresses this vessel talks to (static on our bus, docs/can.md).
struct CanAddresses {
  std::uint8_t controller = 0x10;  ///< this firmware's own address
  std::uint8_t sensors = 0x20;     ///< the vessel's GNSS/IMU
  std::uint8_t leader = 0x10;      ///< the leader's controller (followers)
};

enum class AllocationKind { kNone, kRudderThruster };

/// Mapping of [tau_u, tau_r] to a thruster and a rudder (docs/firmware.md); tau_p always goes out
/// in the generalized-force command only (NMEA 2000 has no roll-fin order).
struct AllocationSettings {
  AllocationKind kind = AllocationKind::kNone;
  double max_thrust_n = 50.0;               ///< thrust at 100 % speed order
  double rudder_moment_nm_per_rad = 20.0;   ///< yaw moment per rudder angle at the nominal speed
  double max_rudder_rad = 0.6;
  std::uint8_t thruster_identifier = 0;
  std::uint8_t rudder_instance = 0;
  /// 128006 command timeout the thruster applies (a multiple of 5 ms in [0.005, 1.26] s, longer than
  /// period_s); nullopt: sent as not available and the thruster keeps its own setting.
  std::optional<double> thruster_timeout_s;
};

struct RealtimeSettings {
  bool lock_memory = true;
  int fifo_priority = 0;  ///< 0: keep the default scheduler
  int cpu = -1;           ///< -1: no affinity
};

struct FirmwareConfig {
  int vessel = 0;
  bool is_leader() const { return vessel == 0; }
  Eigen::Vector2d offset_body_m = Eigen::Vector2d::Zero();  ///< followers: L_j in the leader's body frame
  std::optional<ctl::OffsetChange> offset_change;           ///< followers: a formation change during the mission
  ctl::FormationControlSettings control;
  bool use_observer = true;
  ObserverGains observer_gains;
  CanAddresses can;
  SensorTimeouts timeouts;
  double failsafe_hold_s = 1.0;       ///< fresh data this long before leaving failsafe
  double origin_latitude_deg = 0.0;   ///< local north/east origin
  double origin_longitude_deg = 0.0;
  AllocationSettings allocation;
  RealtimeSettings realtime;
  int max_frames_per_cycle = 128;     ///< receive drain bound (three vessels send ~55 frames a cycle)
};

/// The vessel controller this configuration describes (the same wiring the simulator uses).
inline ctl::VesselControllerSettings vessel_controller_settings(const FirmwareConfig& c) {
  ctl::VesselControllerSettings s;
  s.control = c.control;
  s.leader = c.is_leader();
  s.offset_body_m = c.offset_body_m;
  s.offset_change = c.offset_change;
  s.use_observer = c.use_observer;
  s.observer_gains = c.observer_gains;
  return s;
}

/// Parses a configuration (keys and bounds in docs/firmware.md); on failure nullopt and a one-line,
/// printable error naming the file, line and key.
std::optional<FirmwareConfig> parse_firmware_config(const std::string& text, const std::string& name,
                                                    std::string& error);
std::optional<FirmwareConfig> load_firmware_config(const std::string& path, std::string& error);

}  // namespace usv::fw
