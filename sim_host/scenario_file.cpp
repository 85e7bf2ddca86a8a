#include "scenario_file.hpp"

#include <cmath>
#include <cstdio>
#include <set>
#include <utility>
#include <vector>

#include "key_value_file.hpp"
#include "shared_keys.hpp"

namespace usv::sim {

std::optional<std::string> run_length_error(double duration_s, double period_s) {
  switch (bounds::check_run_length(duration_s, period_s)) {
    case bounds::RunLength::kOk:
      return std::nullopt;
    case bounds::RunLength::kShorterThanPeriod:
      return "duration " + cfg::number_text(duration_s) + " s is shorter than one control period (" + cfg::number_text(period_s) + " s)";
    case bounds::RunLength::kTooManyPeriods:
      break;
  }
  return "duration / period = " + cfg::number_text(duration_s) + " s / " + cfg::number_text(period_s) + " s = " + cfg::number_text(duration_s / period_s) +
         " control periods, at most " + cfg::number_text(bounds::kMaxControlPeriods);
}

std::optional<Scenario> parse_scenario(const std::string& text, const std::string& name, std::string& error) {
  std::set<std::string> keys = {"title",    "case_id", "followers", "initial.leader", "q_diagonal",
                                "duration_s", "period_s", "band_m",  "disturbance_scale", "td_speed_factor_radps",
                                "td_trigger_m", "separation_m", "reconfigure.at_s"};
  keys.insert(cfg::leader_path_keys().begin(), cfg::leader_path_keys().end());
  for (int i = 0; i < kMaxVessels; ++i) {
    const std::set<std::string> model = cfg::vessel_param_keys(std::string(kVesselNames[i]) + ".");
    keys.insert(model.begin(), model.end());
    if (i == 0) continue;
    keys.insert(std::string("initial.") + kVesselNames[i]);
    keys.insert("offset" + std::to_string(i) + "_m");
    keys.insert("reconfigure.offset" + std::to_string(i) + "_m");
  }
  std::optional<cfg::KeyValueFile> parsed = cfg::KeyValueFile::parse(text, name, keys, error);
  if (!parsed) return std::nullopt;
  cfg::KeyValueFile& f = *parsed;

  Scenario s;
  s.q_diagonal.setOnes();
  std::vector<double> v;
  s.title = f.has("title") ? f.text("title") : name;
  long case_id = 0;  // docs/scenarios.md: 1-3, 0 = none (a cast of any double to int was undefined)
  if (f.integer_in("case_id", false, bounds::kCaseId, case_id)) s.case_id = static_cast<int>(case_id);
  if (!f.failed()) cfg::read_leader_path(f, s.leader_path);
  long followers = s.followers;
  if (!f.failed() && f.integer_in("followers", false, bounds::kFollowers, followers)) s.followers = static_cast<int>(followers);
  // Keys of followers beyond the fleet are mistakes, not leftovers: refused.
  for (int i = s.vessel_count(); i < kMaxVessels && !f.failed(); ++i) {
    const std::string vessel = kVesselNames[i];
    std::set<std::string> extra = cfg::vessel_param_keys(vessel + ".");
    extra.insert({"initial." + vessel, "offset" + std::to_string(i) + "_m", "reconfigure.offset" + std::to_string(i) + "_m"});
    for (const std::string& key : extra) {
      if (f.has(key)) {
        f.fail(key, "there is no " + vessel + ": followers = " + std::to_string(s.followers));
        break;
      }
    }
  }
  for (int j = 0; j < s.followers && !f.failed(); ++j) {
    cfg::read_offset(f, "offset" + std::to_string(j + 1) + "_m", s.offsets_body_m[j]);
  }
  for (int i = 0; i < s.vessel_count() && !f.failed(); ++i) {
    cfg::read_vessel_params(f, std::string(kVesselNames[i]) + ".", s.vessels[i]);
  }
  if (!f.failed() && f.has("reconfigure.at_s")) {
    Reconfiguration r;
    f.number_in("reconfigure.at_s", true, bounds::kReconfigureAtS, r.at_s);
    for (int j = 0; j < s.followers && !f.failed(); ++j) {
      cfg::read_offset(f, "reconfigure.offset" + std::to_string(j + 1) + "_m", r.offsets_body_m[j]);
    }
    s.reconfigure = r;
  } else if (!f.failed()) {
    for (int j = 0; j < s.followers; ++j) {
      const std::string key = "reconfigure.offset" + std::to_string(j + 1) + "_m";
      if (f.has(key)) {
        f.fail(key, "a new offset needs reconfigure.at_s, the time of the change");
        break;
      }
    }
  }
  for (int i = 0; i < s.vessel_count() && !f.failed(); ++i) {
    const std::string key = std::string("initial.") + kVesselNames[i];
    if (!f.numbers(key, 3, true, bounds::kLengthM, v)) break;
    if (std::hypot(v[0], v[1]) > bounds::kMaxDistanceFromOriginM) {
      f.fail(key, "expected x, y within " + cfg::number_text(bounds::kMaxDistanceFromOriginM) + " m of the origin, got " +
                      cfg::quoted(f.text(key)));
    } else if (bounds::check(v[2], bounds::kAngleRad) != bounds::Check::kOk) {
      f.fail(key, "expected the heading in " + cfg::range_text(bounds::kAngleRad) + ", got " + cfg::quoted(f.text(key)));
    }
    s.initial_states[i] = State::Zero();
    s.initial_states[i][kX] = v[0];
    s.initial_states[i][kY] = v[1];
    s.initial_states[i][kPsi] = v[2];
  }
  if (!f.failed()) {
    cfg::read_controller_keys(f, s.q_diagonal, s.period_s, s.td_speed_factor_radps, s.td_trigger_m, s.separation_m);
  }
  if (!f.failed()) f.number_in("duration_s", true, bounds::kDurationS, s.duration_s);
  if (!f.failed()) f.number_in("band_m", false, bounds::kBandM, s.band_m);
  if (!f.failed()) f.number_in("disturbance_scale", false, bounds::kDisturbanceScale, s.disturbance.scale);
  if (!f.failed()) {
    if (const auto err = run_length_error(s.duration_s, s.period_s)) f.fail("duration_s", *err);
  }
  return f.finish(std::move(s), error);
}

std::optional<Scenario> load_scenario_file(const std::string& path, std::string& error) {
  std::string text;
  if (!cfg::read_text_file(path, text, error, "scenario file ")) return std::nullopt;
  return parse_scenario(text, path, error);
}

}  // namespace usv::sim
