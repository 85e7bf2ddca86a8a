#pragma once
#include <optional>
#include <string>

#include "scenario.hpp"

namespace usv::sim {

/// Parses a scenario file (format in docs/scenarios.md). On failure returns nullopt and sets
/// `error` to one line naming the file, the line and the key ("case1.scn:7: key 'period_s': ...").
std::optional<Scenario> load_scenario_file(const std::string& path, std::string& error);

/// Parses scenario text; `name` is used in error messages.
std::optional<Scenario> parse_scenario(const std::string& text, const std::string& name, std::string& error);

}  // namespace usv::sim
