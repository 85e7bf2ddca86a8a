#include "scenario_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <vector>

namespace usv::sim {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

/// Comma-separated finite numbers; false on any other text.
bool parse_numbers(const std::string& text, std::vector<double>& out) {
  out.clear();
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item = trim(item);
    errno = 0;
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || end == nullptr || *end != '\0' || errno == ERANGE || !std::isfinite(x)) return false;
    out.push_back(x);
  }
  return !out.empty();
}

struct Entry {
  std::string value;
  int line = 0;
};

}  // namespace

std::optional<Scenario> parse_scenario(const std::string& text, const std::string& name, std::string& error) {
  static const std::set<std::string> kKeys = {
      "title", "case_id", "path", "path.origin_m", "path.velocity_mps", "path.centre_m", "path.radius_m",
      "path.omega_radps", "path.phase_rad", "path.speed_x_mps", "path.amplitude_m", "offset1_m", "offset2_m",
      "initial.leader", "initial.follower1", "initial.follower2", "q_diagonal", "duration_s", "period_s", "band_m",
      "disturbance_scale", "td_speed_factor_radps", "td_trigger_m"};
  std::map<std::string, Entry> entries;
  std::istringstream in(text);
  std::string raw;
  int line_no = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string line = trim(raw.substr(0, raw.find('#')));
    if (line.empty()) continue;
    const auto eq = line.find('=');
    if (eq == std::string::npos) {
      error = name + ":" + std::to_string(line_no) + ": expected 'key = value', got '" + line + "'";
      return std::nullopt;
    }
    const std::string key = trim(line.substr(0, eq));
    const std::string value = trim(line.substr(eq + 1));
    if (kKeys.count(key) == 0) {
      error = name + ":" + std::to_string(line_no) + ": unknown key '" + key + "'";
      return std::nullopt;
    }
    if (entries.count(key) != 0) {
      error = name + ":" + std::to_string(line_no) + ": key '" + key + "' given twice (first on line " +
              std::to_string(entries[key].line) + ")";
      return std::nullopt;
    }
    entries[key] = Entry{value, line_no};
  }

  Scenario s;
  s.q_diagonal.setOnes();
  bool failed = false;
  const auto fail = [&](const std::string& key, const std::string& what) {
    if (failed) return;
    failed = true;
    const auto it = entries.find(key);
    error = it == entries.end() ? name + ": missing key '" + key + "'"
                                : name + ":" + std::to_string(it->second.line) + ": key '" + key + "': " + what;
  };
  // Numbers of a key, with the count it must have; `positive` also requires every value > 0.
  const auto numbers = [&](const std::string& key, std::size_t count, bool required, bool positive,
                           std::vector<double>& out) {
    const auto it = entries.find(key);
    if (it == entries.end()) {
      if (required) fail(key, "");
      return false;
    }
    if (!parse_numbers(it->second.value, out) || out.size() != count) {
      fail(key, "expected " + std::to_string(count) + (count == 1 ? " number" : " comma-separated numbers") +
                    ", got '" + it->second.value + "'");
      return false;
    }
    for (double x : out) {
      if (positive && !(x > 0.0)) {
        fail(key, "expected positive values, got '" + it->second.value + "'");
        return false;
      }
    }
    return true;
  };
  std::vector<double> v;
  s.title = entries.count("title") ? entries["title"].value : name;
  if (numbers("case_id", 1, false, false, v)) s.case_id = static_cast<int>(v[0]);

  if (entries.count("path") == 0) {
    fail("path", "");
  } else {
    const std::string kind = entries["path"].value;
    if (kind == "line") {
      std::vector<double> origin, vel;
      if (numbers("path.origin_m", 2, true, false, origin) && numbers("path.velocity_mps", 2, true, false, vel)) {
        s.leader_path = LeaderPath::line(Eigen::Vector2d(origin[0], origin[1]), Eigen::Vector2d(vel[0], vel[1]));
      }
    } else if (kind == "circle") {
      std::vector<double> centre, radius, omega, phase{0.0};
      if (numbers("path.centre_m", 2, true, false, centre) && numbers("path.radius_m", 1, true, true, radius) &&
          numbers("path.omega_radps", 1, true, false, omega)) {
        numbers("path.phase_rad", 1, false, false, phase);
        s.leader_path = LeaderPath::circle(Eigen::Vector2d(centre[0], centre[1]), radius[0], omega[0], phase[0]);
      }
    } else if (kind == "sine") {
      std::vector<double> origin, speed, amp, omega, phase{0.0};
      if (numbers("path.origin_m", 2, true, false, origin) && numbers("path.speed_x_mps", 1, true, false, speed) &&
          numbers("path.amplitude_m", 1, true, false, amp) && numbers("path.omega_radps", 1, true, false, omega)) {
        numbers("path.phase_rad", 1, false, false, phase);
        s.leader_path =
            LeaderPath::sine(Eigen::Vector2d(origin[0], origin[1]), speed[0], amp[0], omega[0], phase[0]);
      }
    } else {
      fail("path", "expected line, circle or sine, got '" + kind + "'");
    }
  }
  for (int j = 0; j < kFollowerCount; ++j) {
    if (numbers("offset" + std::to_string(j + 1) + "_m", 2, true, false, v)) {
      s.offsets_body_m[j] = Eigen::Vector2d(v[0], v[1]);
    }
  }
  for (int i = 0; i < kVesselCount; ++i) {
    if (numbers(std::string("initial.") + kVesselNames[i], 3, true, false, v)) {
      s.initial_states[i] = State::Zero();
      s.initial_states[i][kX] = v[0];
      s.initial_states[i][kY] = v[1];
      s.initial_states[i][kPsi] = v[2];
    }
  }
  if (numbers("q_diagonal", kStateDim, true, true, v)) {
    for (int k = 0; k < kStateDim; ++k) s.q_diagonal[k] = v[static_cast<std::size_t>(k)];
  }
  if (numbers("duration_s", 1, true, true, v)) s.duration_s = v[0];
  if (numbers("period_s", 1, false, true, v)) s.period_s = v[0];
  if (numbers("band_m", 1, false, true, v)) s.band_m = v[0];
  if (numbers("td_speed_factor_radps", 1, false, true, v)) s.td_speed_factor_radps = v[0];
  if (numbers("td_trigger_m", 1, false, true, v)) s.td_trigger_m = v[0];
  if (numbers("disturbance_scale", 1, false, false, v)) {
    if (v[0] < 0.0) fail("disturbance_scale", "expected a number >= 0");
    s.disturbance.scale = v[0];
  }
  if (!failed && s.period_s > 1.0) fail("period_s", "expected at most 1 s");
  if (!failed && s.duration_s < s.period_s) fail("duration_s", "expected at least one control period");
  if (failed) return std::nullopt;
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
