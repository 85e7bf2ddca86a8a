#pragma once
/// Generalized forces to physical actuator orders (docs/firmware.md, "Allocation").
#include "can/command_messages.hpp"
#include "firmware_config.hpp"
#include "model/vessel_types.hpp"

namespace usv::fw {

struct ActuatorOrders {
  can::ThrusterControl thruster;
  can::RudderOrder rudder;
  bool saturated = false;  ///< a set-point was beyond what the actuator can do and was limited
};

/// Thrust proportional to the speed order; yaw moment proportional to the rudder angle.
ActuatorOrders allocate(const AllocationSettings& settings, const Input& tau);

}  // namespace usv::fw
