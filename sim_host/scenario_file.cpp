#include "scenario_file.hpp"

#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "key_value_file.hpp"
#include "path_keys.hpp"

namespace usv::sim {

std::optional<Scenario> parse_scenario(const std::string& text, const std::string& name, std::string& error) {
  std::set<std::string> keys = {"title", "case_id", "offset1_m", "offset2_m", "initial.leader", "initial.follower1",
                                "initial.follower2", "q_diagonal", "duration_s", "period_s", "band_m",
                                "disturbance_scale", "td_speed_factor_radps", "td_trigger_m"};
  keys.insert(cfg::leader_path_keys().begin(), cfg::leader_path_keys().end());
  std::optional<cfg::KeyValueFile> parsed = cfg::KeyValueFile::parse(text, name, keys, error);
  if (!parsed) return std::nullopt;
  cfg::KeyValueFile& f = *parsed;

  Scenario s;
  s.q_diagonal.setOnes();
  std::vector<double> v;
  s.title = f.has("title") ? f.text("title") : name;
  long case_id = 0;  // docs/scenarios.md: 1-3, 0 = none (a cast of any double to int was undefined)
  if (f.integer_in("case_id", false, 0, 3, case_id)) s.case_id = static_cast<int>(case_id);
  if (!f.failed()) cfg::read_leader_path(f, s.leader_path);
  for (int j = 0; j < kFollowerCount && !f.failed(); ++j) {
    if (f.numbers("offset" + std::to_string(j + 1) + "_m", 2, true, false, v)) {
      s.offsets_body_m[j] = Eigen::Vector2d(v[0], v[1]);
    }
  }
  for (int i = 0; i < kVesselCount && !f.failed(); ++i) {
    if (f.numbers(std::string("initial.") + kVesselNames[i], 3, true, false, v)) {
      s.initial_states[i] = State::Zero();
      s.initial_states[i][kX] = v[0];
      s.initial_states[i][kY] = v[1];
      s.initial_states[i][kPsi] = v[2];
    }
  }
  if (!f.failed() && f.numbers("q_diagonal", kStateDim, true, true, v)) {
    for (int k = 0; k < kStateDim; ++k) s.q_diagonal[k] = v[static_cast<std::size_t>(k)];
  }
  if (!f.failed() && f.numbers("duration_s", 1, true, true, v)) s.duration_s = v[0];
  if (!f.failed() && f.numbers("period_s", 1, false, true, v)) s.period_s = v[0];
  if (!f.failed() && f.numbers("band_m", 1, false, true, v)) s.band_m = v[0];
  if (!f.failed() && f.numbers("td_speed_factor_radps", 1, false, true, v)) s.td_speed_factor_radps = v[0];
  if (!f.failed() && f.numbers("td_trigger_m", 1, false, true, v)) s.td_trigger_m = v[0];
  if (!f.failed() && f.numbers("disturbance_scale", 1, false, false, v)) {
    if (v[0] < 0.0) f.fail("disturbance_scale", "expected a number >= 0");
    s.disturbance.scale = v[0];
  }
  if (!f.failed() && s.period_s > 1.0) f.fail("period_s", "expected at most 1 s");
  if (!f.failed() && s.duration_s < s.period_s) f.fail("duration_s", "expected at least one control period");
  if (f.failed()) {
    error = f.error();
    return std::nullopt;
  }
  return s;
}

std::optional<Scenario> load_scenario_file(const std::string& path, std::string& error) {
  std::ifstream file(path);
  if (!file) {
    error = "cannot read scenario file " + path;
    return std::nullopt;
  }
  std::stringstream ss;
  ss << file.rdbuf();
  return parse_scenario(ss.str(), path, error);
}

}  // namespace usv::sim
