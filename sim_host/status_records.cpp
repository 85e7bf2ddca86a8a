#include "status_records.hpp"

#include <cstdio>

#include "scenario.hpp"

namespace usv::sim {

std::string status_csv(const std::vector<StatusRecord>& records) {
  std::string csv = "t_s,vessel,mode,reason,solver_status,solver_iterations,fallback,step_time_s\n";
  char buf[256];
  for (const StatusRecord& r : records) {
    std::snprintf(buf, sizeof buf, "%.3f,%s,%s,%s,%u,%u,%d,%.6f\n", r.t_s, kVesselNames[static_cast<std::size_t>(r.vessel)],
                  can::to_string(r.status.mode), can::to_string(r.status.reason), r.status.solver_status,
                  r.status.solver_iterations, r.status.fallback ? 1 : 0, r.status.step_time_s.value_or(-1.0));
    csv += buf;
  }
  return csv;
}

}  // namespace usv::sim
