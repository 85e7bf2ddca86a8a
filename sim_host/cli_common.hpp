#pragma once
/// Option parsing and output helpers shared by the usv-sim commands.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/input_bounds.hpp"
#include "hal/link_impairment.hpp"
#include "scenario.hpp"
#include "sensing.hpp"
#include "simulation.hpp"

namespace usv::sim {

/// Parsed options: flags map to "" and valued options to their text.
struct Options {
  std::map<std::string, std::string> values;
  bool has(const std::string& key) const { return values.count(key) != 0; }
};

/// A malformed command line (unknown option, an option without its value or given twice, a
/// required option missing): prints "usv-sim: message" and the usage to stderr; returns 2.
int usage_error(const std::string& message, const char* usage);

/// A bad value (of an option, in a scenario file): prints the one line "usv-sim: message" to
/// stderr; returns 2. Nothing has been written to disk when a command returns it.
int value_error(const std::string& message);

/// Returns an error message, or nothing when argv[first..] parsed against the allowed options.
std::optional<std::string> parse_options(int argc, char** argv, int first, const std::vector<std::string>& valued,
                                         const std::vector<std::string>& flags, Options& out);

/// A finite number inside `range` (common/input_bounds.hpp), or the error message
/// ("--period: expected a number in [0.01, 1], got '1e-7'").
std::optional<std::string> parse_real(const std::string& key, const std::string& text, const bounds::Range& range,
                                      double& out);

/// A whole number inside `range`, or the error message.
std::optional<std::string> parse_count(const std::string& key, const std::string& text, const bounds::IntRange& range,
                                       long& out);

/// Applies --period, --band and --duration (those given) to a scenario and checks what they
/// combine with (run length, the differentiator's step); returns an error message.
std::optional<std::string> apply_common(const Options& opts, Scenario& s);

/// --link SPEC (hal::parse_link_spec) and --link-seed S, when given: the impairment, the spec as
/// given and the seed; an error message on a bad spec or seed.
std::optional<std::string> link_from_options(const Options& opts, std::optional<hal::LinkImpairment>& link,
                                             std::string& spec, std::uint64_t& seed);

/// --sensors PROFILE, --sensor-seed S and --gnss-outage START,DURATION, when given
/// (docs/sensing.md): nullopt for `ideal`; an error message naming the option, or the profile
/// file's line and key.
std::optional<std::string> sensing_from_options(const Options& opts, std::optional<SensingOptions>& out);
/// The usage lines of those options.
extern const char* const kSensingUsage;

/// What the values of a scenario break together: the run length (bounds::check_run_length) or
/// the differentiator's step (bounds::td_step_ok); nothing when they fit.
std::optional<std::string> combination_error(const Scenario& s);

/// The scenario of --case N or --scenario FILE (exactly one of them): 0, or the error printed
/// (usage_error or value_error) and 2.
int scenario_from_options(const Options& opts, Scenario& out, const char* usage);

/// timeseries.csv, metrics.json and the method's extra files in dir; 0 or 1 (error set).
int write_run(const RunResult& run, const std::filesystem::path& dir, std::string& error);

}  // namespace usv::sim
