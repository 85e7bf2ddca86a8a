#pragma once
/// The controllers' status frames as a stand-in for the vessels records them (lock-step, HIL),
/// and their CSV file (status.csv, docs/firmware.md).
#include <string>
#include <vector>

#include "can/status_messages.hpp"

namespace usv::sim {

/// One decoded status frame.
struct StatusRecord {
  double t_s = 0.0;  ///< simulation time it arrived (-1 before time 0)
  int vessel = 0;
  can::ControllerStatus status;
};

/// status.csv: t_s,vessel,mode,reason,solver_status,solver_iterations,fallback,step_time_s.
std::string status_csv(const std::vector<StatusRecord>& records);

}  // namespace usv::sim
