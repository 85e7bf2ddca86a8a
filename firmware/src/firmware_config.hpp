#pragma once
/// One vessel's firmware configuration (docs/firmware.md); read once at start-up.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "common/input_bounds.hpp"
#include "controller/controller_settings.hpp"
#include "controller/leader_link.hpp"
#include "controller/vessel_controller.hpp"
#include "sensor_measurements.hpp"
#include "fleet_link_client.hpp"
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

/// The fleet link (docs/link.md, "The vessel's end"; docs/firmware.md, `link.*`).
struct LinkConfig {
  enum class Transport : std::uint8_t { kNone = 0, kUdp = 1 };
  Transport transport = Transport::kNone;
  std::string bind_address = "0.0.0.0";
  std::uint16_t port = 0;                                    ///< the local UDP port
  std::vector<std::pair<std::string, std::uint16_t>> peers;  ///< unicast: every other vessel
  std::string multicast_group;                               ///< instead of peers
  std::uint16_t multicast_port = 0;
  std::string key_file;                                      ///< the fleet key (mode 0600)
  std::uint16_t fleet_id = 1;
  int vessel_count = 3;                                      ///< vessels of the fleet, ids 0 .. count - 1
  int leader_id = 0;
  double max_age_s = 5.0;                                    ///< datagrams older than this are refused
  ctl::LeaderLinkSettings leader;                            ///< degraded / failsafe ages of the trajectory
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
  LinkConfig link;
  int max_frames_per_cycle = 128;     ///< receive drain bound (three vessels send ~55 frames a cycle)
  /// `estimator = on`: the onboard estimator fuses the standard sensor set (docs/sensing.md) and
  /// the controller steers by its estimate; its health is the failsafe's. off: the state is
  /// assembled from the latest 129025, 127257, 127251, 130578 and roll-rate frames as they are.
  bool estimator = false;
  SensorDeclarations sensors;         ///< the estimator's `estimator.*` keys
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
  if (c.estimator) s.estimator = ekf_settings(c.sensors, c.control.period_s);
  return s;
}

/// The fleet link's end this configuration describes.
inline fleet::FleetLinkSettings fleet_link_settings(const FirmwareConfig& c) {
  fleet::FleetLinkSettings s;
  s.fleet_id = c.link.fleet_id;
  s.own_id = static_cast<std::uint8_t>(c.vessel);
  s.leader_id = static_cast<std::uint8_t>(c.link.leader_id);
  s.vessel_count = static_cast<std::uint8_t>(c.link.vessel_count);
  s.max_age_s = c.link.max_age_s;
  s.period_s = c.control.period_s;
  s.leader = c.link.leader;
  return s;
}

/// Parses a configuration (keys and bounds in docs/firmware.md); on failure nullopt and a one-line,
/// printable error naming the file, line and key.
std::optional<FirmwareConfig> parse_firmware_config(const std::string& text, const std::string& name,
                                                    std::string& error);
std::optional<FirmwareConfig> load_firmware_config(const std::string& path, std::string& error);

/// The `estimator = on` and `estimator.*` lines of a configuration for these declarations; a
/// configuration holding them parses back to exactly them.
std::string estimator_config_text(const SensorDeclarations& declarations);

}  // namespace usv::fw
