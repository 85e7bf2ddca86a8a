#include "path_keys.hpp"

#include <vector>

namespace usv::cfg {

const std::set<std::string>& leader_path_keys() {
  static const std::set<std::string> keys = {"path",           "path.origin_m",    "path.velocity_mps",
                                             "path.centre_m",  "path.radius_m",    "path.omega_radps",
                                             "path.phase_rad", "path.speed_x_mps", "path.amplitude_m"};
  return keys;
}

bool read_leader_path(KeyValueFile& f, LeaderPath& path) {
  if (!f.has("path")) {
    f.fail("path", "");
    return false;
  }
  const std::string kind = f.text("path");
  if (kind != "line" && kind != "circle" && kind != "sine") {
    f.fail("path", "expected line, circle or sine, got '" + kind + "'");
    return false;
  }
  if (kind == "line") {
    std::vector<double> origin;
    std::vector<double> vel;
    if (!f.numbers("path.origin_m", 2, true, false, origin) || !f.numbers("path.velocity_mps", 2, true, false, vel)) {
      return false;
    }
    path = LeaderPath::line(Eigen::Vector2d(origin[0], origin[1]), Eigen::Vector2d(vel[0], vel[1]));
    return true;
  }
  std::vector<double> omega;
  std::vector<double> phase{0.0};
  if (kind == "circle") {
    std::vector<double> centre;
    std::vector<double> radius;
    if (!f.numbers("path.centre_m", 2, true, false, centre) || !f.numbers("path.radius_m", 1, true, true, radius) ||
        !f.numbers("path.omega_radps", 1, true, false, omega)) {
      return false;
    }
    if (f.has("path.phase_rad") && !f.numbers("path.phase_rad", 1, false, false, phase)) return false;
    path = LeaderPath::circle(Eigen::Vector2d(centre[0], centre[1]), radius[0], omega[0], phase[0]);
    return true;
  }
  std::vector<double> origin;
  std::vector<double> speed;
  std::vector<double> amp;
  if (!f.numbers("path.origin_m", 2, true, false, origin) || !f.numbers("path.speed_x_mps", 1, true, false, speed) ||
      !f.numbers("path.amplitude_m", 1, true, false, amp) || !f.numbers("path.omega_radps", 1, true, false, omega)) {
    return false;
  }
  if (f.has("path.phase_rad") && !f.numbers("path.phase_rad", 1, false, false, phase)) return false;
  path = LeaderPath::sine(Eigen::Vector2d(origin[0], origin[1]), speed[0], amp[0], omega[0], phase[0]);
  return true;
}

}  // namespace usv::cfg
