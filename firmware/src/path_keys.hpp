#pragma once
/// The leader's path as written in scenario and firmware files (docs/scenarios.md).
#include <set>
#include <string>

#include "formation/leader_path.hpp"
#include "key_value_file.hpp"

namespace usv::cfg {

/// path, path.origin_m, path.velocity_mps, path.centre_m, ... (every key a path may use).
const std::set<std::string>& leader_path_keys();

/// Reads the path keys; false with the error recorded in `file` when they are missing or bad.
bool read_leader_path(KeyValueFile& file, LeaderPath& path);

}  // namespace usv::cfg
