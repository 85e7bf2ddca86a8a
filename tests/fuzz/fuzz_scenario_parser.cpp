// Fuzz target: the scenario-file parser of the simulator (sim_host/scenario_file.*, docs/scenarios.md),
// compiled alone with the key = value reader it shares with the firmware (not the usv_sim library).
//
// Input: the scenario text, any bytes. Checked: parse_scenario returns; on failure the error is
// one non-empty line starting with the file name; on success the documented value rules hold:
// case_id 0..3, every number finite, q_diagonal > 0, duration_s > 0 and at least period_s,
// 0 < period_s <= 1, band_m > 0, disturbance_scale >= 0, td_* > 0, circle radius > 0.
#include <cmath>
#include <string>

#include "fuzz_support.hpp"
#include "scenario_file.hpp"

namespace {

bool finite2(const Eigen::Vector2d& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

void check_scenario(const usv::sim::Scenario& s) {
  FUZZ_CHECK(s.case_id >= 0 && s.case_id <= 3, "case_id 0..3 (docs/scenarios.md)");
  const auto& p = s.leader_path;
  FUZZ_CHECK(finite2(p.origin_m) && finite2(p.velocity_mps) && std::isfinite(p.radius_m) &&
                 std::isfinite(p.amplitude_m) && std::isfinite(p.omega_radps) && std::isfinite(p.phase_rad),
             "leader path finite");
  if (p.kind == usv::PathKind::kCircle) FUZZ_CHECK(p.radius_m > 0.0, "circle radius > 0");
  for (const auto& o : s.offsets_body_m) FUZZ_CHECK(finite2(o), "offsets finite");
  for (const auto& x : s.initial_states) FUZZ_CHECK(x.allFinite(), "initial states finite");
  for (int k = 0; k < s.q_diagonal.size(); ++k) {
    FUZZ_CHECK(std::isfinite(s.q_diagonal[k]) && s.q_diagonal[k] > 0.0, "q_diagonal > 0");
  }
  FUZZ_CHECK(std::isfinite(s.period_s) && s.period_s > 0.0 && s.period_s <= 1.0, "0 < period_s <= 1");
  FUZZ_CHECK(std::isfinite(s.duration_s) && s.duration_s > 0.0 && s.duration_s >= s.period_s,
             "duration_s > 0 and at least one period");
  FUZZ_CHECK(std::isfinite(s.band_m) && s.band_m > 0.0, "band_m > 0");
  FUZZ_CHECK(std::isfinite(s.disturbance.scale) && s.disturbance.scale >= 0.0, "disturbance_scale >= 0");
  FUZZ_CHECK(std::isfinite(s.td_speed_factor_radps) && s.td_speed_factor_radps > 0.0, "td_speed_factor_radps > 0");
  FUZZ_CHECK(std::isfinite(s.td_trigger_m) && s.td_trigger_m > 0.0, "td_trigger_m > 0");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string name = "fuzz.scn";
  std::string error;
  const std::optional<usv::sim::Scenario> s = usv::sim::parse_scenario(text, name, error);
  if (s) {
    check_scenario(*s);
  } else {
    FUZZ_CHECK(!error.empty(), "a failure sets an error");
    FUZZ_CHECK(error.find('\n') == std::string::npos, "the error is one line");
    FUZZ_CHECK(error.compare(0, name.size(), name) == 0, "the error starts with the file name");
  }
  return 0;
}
