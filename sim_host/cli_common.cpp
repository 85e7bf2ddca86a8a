#include "cli_common.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "result_files.hpp"
#include "scenario_file.hpp"

namespace usv::sim {

int usage_error(const std::string& message, const char* usage) {
  std::fprintf(stderr, "usv-sim: %s\n%s", message.c_str(), usage);
  return 2;
}

/// Returns an error message, or nothing when argv parsed against the allowed options.
std::optional<std::string> parse_options(int argc, char** argv, int first, const std::vector<std::string>& valued,
                                         const std::vector<std::string>& flags, Options& out) {
  for (int k = first; k < argc; ++k) {
    std::string arg = argv[k];
    std::string value;
    bool inline_value = false;
    if (const auto eq = arg.find('='); arg.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
      inline_value = true;
    }
    const bool is_valued = std::find(valued.begin(), valued.end(), arg) != valued.end();
    const bool is_flag = std::find(flags.begin(), flags.end(), arg) != flags.end();
    if (!is_valued && !is_flag) {
      return "unknown option '" + arg + "'";
    }
    if (out.has(arg)) {
      return "option " + arg + " given twice";
    }
    if (is_flag) {
      if (inline_value) {
        return "option " + arg + " takes no value";
      }
      out.values[arg] = "";
      continue;
    }
    if (!inline_value) {
      if (k + 1 >= argc) {
        return "option " + arg + " needs a value";
      }
      value = argv[++k];
    }
    out.values[arg] = value;
  }
  return std::nullopt;
}

/// A strictly positive finite number, or an error message.
std::optional<std::string> parse_positive(const std::string& key, const std::string& text, double& out) {
  errno = 0;
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  if (text.empty() || end == nullptr || *end != '\0' || errno == ERANGE || !std::isfinite(x)) {
    return key + " must be a number, got '" + text + "'";
  }
  if (!(x > 0.0)) {
    return key + " must be positive, got '" + text + "'";
  }
  out = x;
  return std::nullopt;
}

/// Applies --period/--band (and --duration when allowed) to a scenario; returns an error message.
std::optional<std::string> apply_common(const Options& opts, Scenario& s) {
  if (opts.has("--period")) {
    if (auto err = parse_positive("--period", opts.values.at("--period"), s.period_s)) return err;
    if (s.period_s > 1.0) return "--period must be at most 1 s, got '" + opts.values.at("--period") + "'";
  }
  if (opts.has("--band")) {
    if (auto err = parse_positive("--band", opts.values.at("--band"), s.band_m)) return err;
  }
  if (opts.has("--duration")) {
    if (auto err = parse_positive("--duration", opts.values.at("--duration"), s.duration_s)) return err;
    if (s.duration_s > 86400.0) return "--duration must be at most 86400 s, got '" + opts.values.at("--duration") + "'";
  }
  if (s.duration_s < s.period_s) {
    return "--duration must be at least one control period";
  }
  return std::nullopt;
}

/// A positive whole number, or an error message.
std::optional<std::string> parse_count(const std::string& key, const std::string& text, long max, long& out) {
  errno = 0;
  char* end = nullptr;
  const long x = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || end == nullptr || *end != '\0' || errno == ERANGE) {
    return key + " must be a whole number, got '" + text + "'";
  }
  if (x < 0 || x > max) {
    return key + " must be between 0 and " + std::to_string(max) + ", got '" + text + "'";
  }
  out = x;
  return std::nullopt;
}

int write_run(const RunResult& run, const std::filesystem::path& dir, std::string& error) {
  if (!write_file_atomically(dir / "timeseries.csv", timeseries_csv(run), error) ||
      !write_file_atomically(dir / "metrics.json", run_metrics_json(run) + "\n", error)) {
    return 1;
  }
  for (const auto& [name, content] : run.extra_files) {
    if (!write_file_atomically(dir / name, content, error)) return 1;
  }
  return 0;
}

std::optional<std::string> scenario_from_options(const Options& opts, Scenario& out) {
  if (opts.has("--case") && opts.has("--scenario")) return "give --case or --scenario, not both";
  if (!opts.has("--case") && !opts.has("--scenario")) return "missing --case";
  if (opts.has("--scenario")) {
    std::string error;
    const std::optional<Scenario> s = load_scenario_file(opts.values.at("--scenario"), error);
    if (!s) return error;
    out = *s;
    return std::nullopt;
  }
  const std::string text = opts.values.at("--case");
  const std::optional<Scenario> s =
      (text == "1" || text == "2" || text == "3") ? paper_case(text[0] - '0') : std::nullopt;
  if (!s) return "unknown case '" + text + "' (expected 1, 2 or 3)";
  out = *s;
  return std::nullopt;
}

}  // namespace usv::sim
