#pragma once
/// The keys scenario files (docs/scenarios.md) and firmware configurations (docs/firmware.md)
/// share, read once for both with the bounds of common/input_bounds.hpp: the leader's path,
/// positions and formation offsets, the MPC weights, the control period and the tracking
/// differentiator.
#include <set>
#include <string>

#include <Eigen/Core>

#include "formation/leader_path.hpp"
#include "key_value_file.hpp"
#include "model/vessel_params.hpp"
#include "model/vessel_types.hpp"

namespace usv::cfg {

/// path, path.origin_m, path.velocity_mps, path.centre_m, ... (every key a path may use).
const std::set<std::string>& leader_path_keys();

/// Reads the path keys; false with the error recorded in `file` when they are missing or bad
/// (positions within bounds::kMaxDistanceFromOriginM, speed at most bounds::kMaxSpeedMps, ...).
bool read_leader_path(KeyValueFile& file, LeaderPath& path);

/// A required formation offset "l_x, l_y" (bounds::kOffsetM each).
bool read_offset(KeyValueFile& file, const std::string& key, Eigen::Vector2d& out);

/// q_diagonal (required, bounds::kQWeight each), then the optional period_s,
/// td_speed_factor_radps, td_trigger_m and separation_m (left as given when absent) and the
/// combination of the first two (bounds::td_step_ok). False with the error recorded.
bool read_controller_keys(KeyValueFile& file, Eigen::Matrix<double, kStateDim, 1>& q_diagonal, double& period_s,
                          double& td_speed_factor_radps, double& td_trigger_m, double& separation_m);

/// The names of a vessel model's parameters in files (Table 1; docs/scenarios.md): m_kg,
/// x_udot_kg, ..., each with its bound. `prefix` + name is the key ("follower2." in scenario
/// files, "model." in firmware configurations).
std::set<std::string> vessel_param_keys(const std::string& prefix);

/// Reads every `prefix` + name key present into `params` (absent ones keep their value), then
/// checks that the inertias with added mass (m - X_udot, ...) stay positive. False with the
/// error recorded.
bool read_vessel_params(KeyValueFile& file, const std::string& prefix, VesselParams& params);

/// The `prefix` + name = value lines of every parameter in which `params` differs from Table 1
/// (what usv-sim firmware-config writes for a vessel of its own make).
std::string vessel_param_lines(const std::string& prefix, const VesselParams& params);

/// The message when alpha h is too large (bounds::td_step_ok is false); also usv-sim's.
std::string td_step_error(double td_speed_factor_radps, double period_s);

}  // namespace usv::cfg
