#include "firmware_configs.hpp"

#include <cstdio>
#include <cstdlib>

#include "shared_keys.hpp"

namespace usv::sim {

namespace {

std::string number(double x) { return cfg::exact_text(x); }

std::string path_lines(const LeaderPath& p) {
  switch (p.kind) {
    case PathKind::kLine:
      return "path = line\npath.origin_m = " + number(p.origin_m.x()) + ", " + number(p.origin_m.y()) +
             "\npath.velocity_mps = " + number(p.velocity_mps.x()) + ", " + number(p.velocity_mps.y()) + "\n";
    case PathKind::kCircle:
      return "path = circle\npath.centre_m = " + number(p.origin_m.x()) + ", " + number(p.origin_m.y()) +
             "\npath.radius_m = " + number(p.radius_m) + "\npath.omega_radps = " + number(p.omega_radps) +
             "\npath.phase_rad = " + number(p.phase_rad) + "\n";
    case PathKind::kSine:
      return "path = sine\npath.origin_m = " + number(p.origin_m.x()) + ", " + number(p.origin_m.y()) +
             "\npath.speed_x_mps = " + number(p.velocity_mps.x()) + "\npath.amplitude_m = " + number(p.amplitude_m) +
             "\npath.omega_radps = " + number(p.omega_radps) + "\npath.phase_rad = " + number(p.phase_rad) + "\n";
  }
  return "";
}

}  // namespace

std::string firmware_config_text(const Scenario& s, int vessel, bool article_variant) {
  std::string t = "# usv-fw configuration (docs/firmware.md): case " + std::to_string(s.case_id) + " (" + s.title +
                  "), " + kVesselNames[vessel] + "\n# written by: usv-sim firmware-config --case " +
                  std::to_string(s.case_id) + " --vessel " + std::to_string(vessel) + "\n";
  t += "vessel = " + std::to_string(vessel) + "\n";
  if (vessel > 0) {
    const Eigen::Vector2d& l = s.offsets_body_m[vessel - 1];
    t += "offset_m = " + number(l.x()) + ", " + number(l.y()) + "          # L_j, leader's body frame (x fwd, y stbd)\n";
    if (s.reconfigure) {
      const Eigen::Vector2d& n = s.reconfigure->offsets_body_m[vessel - 1];
      t += "reconfigure.at_s = " + number(s.reconfigure->at_s) + "      # the formation changes: new slot from then on\n" +
           "reconfigure.offset_m = " + number(n.x()) + ", " + number(n.y()) + "\n";
    }
  }
  const std::string model = cfg::vessel_param_lines("model.", s.vessels[vessel]);
  if (!model.empty()) t += "\n# this vessel's model where it differs from Table 1\n" + model;
  t += "\n# the leader's mission path (every vessel knows it)\n" + path_lines(s.leader_path);
  t += "\n# controller\nvariant = " + std::string(article_variant ? "article" : "ours") + "\nperiod_s = " +
       number(s.period_s) + "\nq_diagonal = ";
  for (int k = 0; k < kStateDim; ++k) t += (k ? ", " : "") + number(s.q_diagonal[k]);
  t += "\ntd_speed_factor_radps = " + number(s.td_speed_factor_radps) + "\ntd_trigger_m = " + number(s.td_trigger_m) +
       "\nseparation_m = " + number(s.separation_m) + "\nobserver = on\n";
  t += "\n# CAN (static NMEA 2000 addresses, docs/can.md)\ncan.controller_address = " +
       std::to_string(controller_address(vessel)) + "\ncan.sensor_address = " + std::to_string(sensor_address(vessel)) +
       "\n";
  if (vessel > 0) t += "can.leader_address = " + std::to_string(controller_address(0)) + "\n";
  t += "\n# sensor freshness and failsafe\ntimeout.position_s = 0.35\ntimeout.attitude_s = 0.35\n"
       "timeout.rate_of_turn_s = 0.35\ntimeout.speed_s = 0.35\ntimeout.roll_rate_s = 0.35\n";
  t += "failsafe.hold_s = 1.0\n\n# local north/east origin\norigin.latitude_deg = " + number(kOriginLatitudeDeg) +
       "\norigin.longitude_deg = " + number(kOriginLongitudeDeg) + "\n";
  t += "\n# the fleet link: UDP between the vessels (docs/link.md), here all on one host\nlink.transport = udp\n"
       "link.bind = 127.0.0.1:" + std::to_string(link_port(vessel)) + "\nlink.peers = ";
  for (int i = 0, n = 0; i < s.vessel_count(); ++i) {
    if (i != vessel) t += std::string(n++ ? ", " : "") + "127.0.0.1:" + std::to_string(link_port(i));
  }
  t += "\nlink.key_file = fleet.key\nlink.fleet_id = 1\nlink.vessels = " + std::to_string(s.vessel_count()) +
       "\nlink.degraded_after_s = 1\nlink.failsafe_after_s = 5\n";
  t += "\n# actuators: generalized forces only (rudder_thruster adds 127245 and 128006)\nallocation = none\n";
  // One shared bus: every vessel sends about 19 frames a period and the leader 31 more; the
  // default drain bound (128) holds three vessels, a larger fleet needs room for all of them.
  if (s.vessel_count() > 3) {
    t += "\n# receive drain bound for a fleet of " + std::to_string(s.vessel_count()) + " on one bus\ncan.max_frames_per_cycle = " +
         std::to_string(64 * s.vessel_count()) + "\n";
  }
  return t;
}

}  // namespace usv::sim
