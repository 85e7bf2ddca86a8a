#pragma once
#include <optional>
#include <string>

#include "scenario.hpp"

namespace usv::sim {

/// Parses a scenario file (format and bounds in docs/scenarios.md). On failure returns nullopt and
/// sets `error` to one printable line naming the file, the line and the key
/// ("case1.scn:7: key 'period_s': ...").
std::optional<Scenario> load_scenario_file(const std::string& path, std::string& error);

/// The message when a run of duration_s at period_s breaks bounds::check_run_length (shorter
/// than a period, or more than bounds::kMaxControlPeriods periods); nothing when it is fine.
std::optional<std::string> run_length_error(double duration_s, double period_s);

/// Parses scenario text; `name` is used in error messages.
std::optional<Scenario> parse_scenario(const std::string& text, const std::string& name, std::string& error);

}  // namespace usv::sim
