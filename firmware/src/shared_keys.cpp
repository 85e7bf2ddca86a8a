#include "shared_keys.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

namespace usv::cfg {

namespace {

/// A required point "x, y" within bounds::kMaxDistanceFromOriginM of the origin.
bool read_position(KeyValueFile& f, const std::string& key, Eigen::Vector2d& out) {
  std::vector<double> v;
  if (!f.numbers(key, 2, true, bounds::kLengthM, v)) return false;
  if (std::hypot(v[0], v[1]) > bounds::kMaxDistanceFromOriginM) {
    f.fail(key, "expected a point within " + cfg::number_text(bounds::kMaxDistanceFromOriginM) + " m of the origin, got " +
                    quoted(f.text(key)));
    return false;
  }
  out = Eigen::Vector2d(v[0], v[1]);
  return true;
}

bool read_one(KeyValueFile& f, const std::string& key, bool required, const bounds::Range& range, double& out) {
  return f.number_in(key, required, range, out) || (!required && !f.failed() && !f.has(key));
}

/// The path's largest speed, refused above bounds::kMaxSpeedMps (recorded against `key`).
bool speed_ok(KeyValueFile& f, const std::string& key, const LeaderPath& path) {
  const double speed = path_max_speed_mps(path);
  if (speed > bounds::kMaxSpeedMps) {
    f.fail(key, "the path's speed reaches " + cfg::number_text(speed) + " m/s, at most " + cfg::number_text(bounds::kMaxSpeedMps) +
                    " m/s (the firmware's speed check)");
    return false;
  }
  return true;
}

constexpr bounds::Range kSpeedComponentMps{-bounds::kMaxSpeedMps, bounds::kMaxSpeedMps};

}  // namespace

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
    f.fail("path", "expected line, circle or sine, got " + quoted(kind));
    return false;
  }
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  if (kind == "line") {
    std::vector<double> vel;
    if (!read_position(f, "path.origin_m", origin) ||
        !f.numbers("path.velocity_mps", 2, true, kSpeedComponentMps, vel)) {
      return false;
    }
    path = LeaderPath::line(origin, Eigen::Vector2d(vel[0], vel[1]));
    return speed_ok(f, "path.velocity_mps", path);
  }
  double omega = 0.0;
  double phase = 0.0;
  if (kind == "circle") {
    double radius = 0.0;
    if (!read_position(f, "path.centre_m", origin) || !read_one(f, "path.radius_m", true, bounds::kRadiusM, radius) ||
        !read_one(f, "path.omega_radps", true, bounds::kOmegaRadps, omega) ||
        !read_one(f, "path.phase_rad", false, bounds::kAngleRad, phase)) {
      return false;
    }
    path = LeaderPath::circle(origin, radius, omega, phase);
    return speed_ok(f, "path.omega_radps", path);
  }
  double speed = 0.0;
  double amplitude = 0.0;
  if (!read_position(f, "path.origin_m", origin) ||
      !read_one(f, "path.speed_x_mps", true, kSpeedComponentMps, speed) ||
      !read_one(f, "path.amplitude_m", true, bounds::kLengthM, amplitude) ||
      !read_one(f, "path.omega_radps", true, bounds::kOmegaRadps, omega) ||
      !read_one(f, "path.phase_rad", false, bounds::kAngleRad, phase)) {
    return false;
  }
  path = LeaderPath::sine(origin, speed, amplitude, omega, phase);
  return speed_ok(f, "path.omega_radps", path);
}

bool read_offset(KeyValueFile& f, const std::string& key, Eigen::Vector2d& out) {
  std::vector<double> v;
  if (!f.numbers(key, 2, true, bounds::kOffsetM, v)) return false;
  out = Eigen::Vector2d(v[0], v[1]);
  return true;
}

bool read_controller_keys(KeyValueFile& f, Eigen::Matrix<double, kStateDim, 1>& q_diagonal, double& period_s,
                          double& td_speed_factor_radps, double& td_trigger_m, double& separation_m) {
  std::vector<double> v;
  if (!f.numbers("q_diagonal", kStateDim, true, bounds::kQWeight, v)) return false;
  for (int k = 0; k < kStateDim; ++k) q_diagonal[k] = v[static_cast<std::size_t>(k)];
  if (!read_one(f, "period_s", false, bounds::kPeriodS, period_s) ||
      !read_one(f, "td_speed_factor_radps", false, bounds::kTdSpeedFactorRadps, td_speed_factor_radps) ||
      !read_one(f, "td_trigger_m", false, bounds::kTdTriggerM, td_trigger_m) ||
      !read_one(f, "separation_m", false, bounds::kSeparationM, separation_m)) {
    return false;
  }
  if (!bounds::td_step_ok(td_speed_factor_radps, period_s)) {
    f.fail(f.has("td_speed_factor_radps") ? "td_speed_factor_radps" : "period_s",
           td_step_error(td_speed_factor_radps, period_s));
    return false;
  }
  return true;
}

std::string td_step_error(double td_speed_factor_radps, double period_s) {
  return "td_speed_factor_radps x period_s = " + cfg::number_text(td_speed_factor_radps) + " x " + cfg::number_text(period_s) + " = " +
         cfg::number_text(td_speed_factor_radps * period_s) + ", at most " + cfg::number_text(bounds::kMaxTdSpeedTimesPeriod) +
         " (the differentiator's Euler step)";
}

namespace {

struct VesselParamKey {
  const char* name = nullptr;
  double VesselParams::*field = nullptr;
  bounds::Range range = bounds::kDamping;
};

// Table 1, in the order of VesselParams.
constexpr std::array<VesselParamKey, 18> kVesselParamKeys = {{
    {"m_kg", &VesselParams::mass_kg, bounds::kMassKg},
    {"x_udot_kg", &VesselParams::x_udot_kg, bounds::kAddedMass},
    {"y_vdot_kg", &VesselParams::y_vdot_kg, bounds::kAddedMass},
    {"k_pdot_kgm2", &VesselParams::k_pdot_kgm2, bounds::kAddedMass},
    {"n_rdot_kgm2", &VesselParams::n_rdot_kgm2, bounds::kAddedMass},
    {"i_x_kgm2", &VesselParams::inertia_x_kgm2, bounds::kInertiaKgm2},
    {"i_z_kgm2", &VesselParams::inertia_z_kgm2, bounds::kInertiaKgm2},
    {"x_u_kgps", &VesselParams::x_u_kgps, bounds::kDamping},
    {"x_uu_kgpm", &VesselParams::x_uu_kgpm, bounds::kDamping},
    {"y_v_kgps", &VesselParams::y_v_kgps, bounds::kDamping},
    {"y_vv_kgpm", &VesselParams::y_vv_kgpm, bounds::kDamping},
    {"k_p_kgm2ps", &VesselParams::k_p_kgm2ps, bounds::kDamping},
    {"k_pp_kgm2", &VesselParams::k_pp_kgm2, bounds::kDamping},
    {"n_r_kgm2ps", &VesselParams::n_r_kgm2ps, bounds::kDamping},
    {"n_rr_kgm2", &VesselParams::n_rr_kgm2, bounds::kDamping},
    {"w_n", &VesselParams::weight_n, bounds::kWeightN},
    {"z_g_m", &VesselParams::z_g_m, bounds::kCentreHeightM},
    {"z_b_m", &VesselParams::z_b_m, bounds::kCentreHeightM},
}};


}  // namespace

std::set<std::string> vessel_param_keys(const std::string& prefix) {
  std::set<std::string> keys;
  for (const VesselParamKey& k : kVesselParamKeys) keys.insert(prefix + k.name);
  return keys;
}

bool read_vessel_params(KeyValueFile& file, const std::string& prefix, VesselParams& params) {
  std::string last;
  for (const VesselParamKey& k : kVesselParamKeys) {
    const std::string key = prefix + k.name;
    if (!file.has(key)) continue;
    if (!file.number_in(key, false, k.range, params.*(k.field))) return false;
    last = key;
  }
  if (last.empty()) return true;
  if (!(params.m11() > 0.0 && params.m22() > 0.0 && params.m33() > 0.0 && params.m44() > 0.0)) {
    file.fail(last, "the masses and inertias with added mass (m - X_udot, m - Y_vdot, I_x - K_pdot, I_z - N_rdot) "
                    "must be positive");
    return false;
  }
  return true;
}

std::string vessel_param_lines(const std::string& prefix, const VesselParams& params) {
  const VesselParams table1;
  std::string out;
  for (const VesselParamKey& k : kVesselParamKeys) {
    if (params.*(k.field) != table1.*(k.field)) out += prefix + k.name + " = " + exact_text(params.*(k.field)) + "\n";
  }
  return out;
}

}  // namespace usv::cfg
