#include "allocation.hpp"

#include <algorithm>
#include <cmath>

namespace usv::fw {

ActuatorOrders allocate(const AllocationSettings& s, const Input& tau) {
  ActuatorOrders out;
  const double thrust_n = tau[kTauU];
  double speed_percent = 100.0 * std::abs(thrust_n) / s.max_thrust_n;
  double rudder_rad = tau[kTauR] / s.rudder_moment_nm_per_rad;
  // Limits are reported (saturated), never hidden: the status frame carries the flag.
  out.saturated = speed_percent > 100.0 || std::abs(rudder_rad) > s.max_rudder_rad;
  speed_percent = std::min(speed_percent, 100.0);
  rudder_rad = std::clamp(rudder_rad, -s.max_rudder_rad, s.max_rudder_rad);
  out.thruster.identifier = s.thruster_identifier;
  out.thruster.power_enable = thrust_n != 0.0;
  out.thruster.direction = thrust_n > 0.0 ? 1 : 0;  // 1 "ready" (forward) / 0 "off"
  out.thruster.speed_percent = std::round(speed_percent);
  out.thruster.command_timeout_s = s.thruster_timeout_s;  // a multiple of 5 ms (checked at configuration)
  out.rudder.instance = s.rudder_instance;
  out.rudder.angle_order_rad = rudder_rad;
  return out;
}

}  // namespace usv::fw
