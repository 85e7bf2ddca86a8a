#pragma once
/// Option parsing and output helpers shared by the usv-sim commands.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "scenario.hpp"
#include "simulation.hpp"

namespace usv::sim {

/// Parsed options: flags map to "" and valued options to their text.
struct Options {
  std::map<std::string, std::string> values;
  bool has(const std::string& key) const { return values.count(key) != 0; }
};

/// Prints "usv-sim: message" and the usage to stderr; returns 2.
int usage_error(const std::string& message, const char* usage);

/// Returns an error message, or nothing when argv[first..] parsed against the allowed options.
std::optional<std::string> parse_options(int argc, char** argv, int first, const std::vector<std::string>& valued,
                                         const std::vector<std::string>& flags, Options& out);

/// A strictly positive finite number, or an error message.
std::optional<std::string> parse_positive(const std::string& key, const std::string& text, double& out);

/// Applies --period/--band (and --duration when allowed) to a scenario; returns an error message.
std::optional<std::string> apply_common(const Options& opts, Scenario& s);

/// A whole number in [0, max], or an error message.
std::optional<std::string> parse_count(const std::string& key, const std::string& text, long max, long& out);

/// The scenario of --case N or --scenario FILE (exactly one of them); an error message otherwise.
std::optional<std::string> scenario_from_options(const Options& opts, Scenario& out);

/// timeseries.csv, metrics.json and the method's extra files in dir; 0 or 1 (error set).
int write_run(const RunResult& run, const std::filesystem::path& dir, std::string& error);

}  // namespace usv::sim
