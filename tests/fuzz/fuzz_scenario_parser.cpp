// Fuzz target: the scenario-file parser of the simulator (sim_host/scenario_file.*, docs/scenarios.md),
// compiled alone with the key = value reader it shares with the firmware (not the usv_sim library).
//
// Input: the scenario text, any bytes. Checked: parse_scenario returns; on failure the error is
// one non-empty line of printable ASCII starting with the file name; on success the documented
// value rules of common/input_bounds.hpp hold: case_id 0..3, every number finite, q_diagonal in
// [1e-3, 1e6], duration_s in (0, 86400], at least period_s and at most 1e6 periods of it,
// period_s in [0.01, 1], band_m in (0, 1000), disturbance_scale in [0, 10], td_* in range with
// alpha h <= 1, circle radius > 0, positions within 20 km, the path's speed at most 10 m/s.
#include <algorithm>
#include <cmath>
#include <string>

#include "common/input_bounds.hpp"
#include "fuzz_support.hpp"
#include "scenario_file.hpp"

namespace {

bool finite2(const Eigen::Vector2d& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }
bool in(double v, const usv::bounds::Range& r) { return usv::bounds::check(v, r) == usv::bounds::Check::kOk; }

void check_scenario(const usv::sim::Scenario& s) {
  FUZZ_CHECK(s.case_id >= 0 && s.case_id <= 3, "case_id 0..3 (docs/scenarios.md)");
  const auto& p = s.leader_path;
  FUZZ_CHECK(finite2(p.origin_m) && finite2(p.velocity_mps) && std::isfinite(p.radius_m) &&
                 std::isfinite(p.amplitude_m) && std::isfinite(p.omega_radps) && std::isfinite(p.phase_rad),
             "leader path finite");
  if (p.kind == usv::PathKind::kCircle) FUZZ_CHECK(p.radius_m > 0.0, "circle radius > 0");
  FUZZ_CHECK(p.origin_m.norm() <= 20000.0, "path origin or centre within 20 km");
  FUZZ_CHECK(usv::path_max_speed_mps(p) <= 10.0, "path speed at most 10 m/s");
  for (const auto& o : s.offsets_body_m) {
    FUZZ_CHECK(in(o.x(), usv::bounds::kOffsetM) && in(o.y(), usv::bounds::kOffsetM), "offsets within 1000 m");
  }
  for (const auto& x : s.initial_states) {
    FUZZ_CHECK(x.allFinite() && std::hypot(x[usv::kX], x[usv::kY]) <= 20000.0, "initial states within 20 km");
  }
  for (int k = 0; k < s.q_diagonal.size(); ++k) FUZZ_CHECK(in(s.q_diagonal[k], usv::bounds::kQWeight), "q_diagonal");
  FUZZ_CHECK(in(s.period_s, usv::bounds::kPeriodS), "period_s in [0.01, 1]");
  FUZZ_CHECK(in(s.duration_s, usv::bounds::kDurationS) && s.duration_s >= s.period_s &&
                 s.duration_s / s.period_s <= usv::bounds::kMaxControlPeriods,
             "duration_s in (0, 86400], at least one period, at most 1e6 of them");
  FUZZ_CHECK(in(s.band_m, usv::bounds::kBandM), "band_m in (0, 1000)");
  FUZZ_CHECK(in(s.disturbance.scale, usv::bounds::kDisturbanceScale), "disturbance_scale in [0, 10]");
  FUZZ_CHECK(in(s.td_speed_factor_radps, usv::bounds::kTdSpeedFactorRadps) &&
                 s.td_speed_factor_radps * s.period_s <= 1.0,
             "td_speed_factor_radps in range, alpha h <= 1");
  FUZZ_CHECK(in(s.td_trigger_m, usv::bounds::kTdTriggerM), "td_trigger_m in [0, 100]");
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
    FUZZ_CHECK(std::all_of(error.begin(), error.end(), [](char ch) { return ch >= 0x20 && ch < 0x7F; }),
               "the error is printable ASCII");
  }
  return 0;
}
