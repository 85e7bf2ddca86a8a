#include "cli_common.hpp"

#include <algorithm>
#include <cstdio>

#include "hal/link_spec.hpp"
#include "key_value_file.hpp"
#include "result_files.hpp"
#include "scenario_file.hpp"
#include "shared_keys.hpp"

namespace usv::sim {

int usage_error(const std::string& message, const char* usage) {
  std::fprintf(stderr, "usv-sim: %s\n%s", cfg::printable(message, 0).c_str(), usage);
  return 2;
}

int value_error(const std::string& message) {
  std::fprintf(stderr, "usv-sim: %s\n", cfg::printable(message, 0).c_str());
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
      return "unknown option " + cfg::quoted(arg);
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

std::optional<std::string> parse_real(const std::string& key, const std::string& text, const bounds::Range& range,
                                      double& out) {
  double x = 0.0;
  if (!cfg::parse_number(text, x) || bounds::check(x, range) != bounds::Check::kOk) {
    return key + ": expected a number in " + cfg::range_text(range) + ", got " + cfg::quoted(text);
  }
  out = x;
  return std::nullopt;
}

std::optional<std::string> parse_count(const std::string& key, const std::string& text, const bounds::IntRange& range,
                                       long& out) {
  long x = 0;
  if (!cfg::parse_integer(text, x) || !bounds::contains(range, x)) {
    return key + ": expected a whole number in " + cfg::range_text(range) + ", got " + cfg::quoted(text);
  }
  out = x;
  return std::nullopt;
}

std::optional<std::string> link_from_options(const Options& opts, std::optional<hal::LinkImpairment>& link,
                                             std::string& spec, std::uint64_t& seed) {
  if (opts.has("--link")) {
    std::string error;
    spec = opts.values.at("--link");
    link = hal::parse_link_spec(spec, error);
    if (!link) return "--link: " + error;
  }
  if (opts.has("--link-seed")) {
    long s = 0;
    if (auto err = parse_count("--link-seed", opts.values.at("--link-seed"), bounds::kSeed, s)) return err;
    seed = static_cast<std::uint64_t>(s);
  }
  return std::nullopt;
}

std::optional<std::string> apply_common(const Options& opts, Scenario& s) {
  if (opts.has("--period")) {
    if (auto err = parse_real("--period", opts.values.at("--period"), bounds::kPeriodS, s.period_s)) return err;
  }
  if (opts.has("--band")) {
    if (auto err = parse_real("--band", opts.values.at("--band"), bounds::kBandM, s.band_m)) return err;
  }
  if (opts.has("--duration")) {
    if (auto err = parse_real("--duration", opts.values.at("--duration"), bounds::kDurationS, s.duration_s)) return err;
  }
  const char* named = opts.has("--duration") ? (opts.has("--period") ? "--duration, --period" : "--duration")
                                             : "--period";
  if (auto err = combination_error(s)) return std::string(named) + ": " + *err;
  return std::nullopt;
}

std::optional<std::string> combination_error(const Scenario& s) {
  if (auto err = run_length_error(s.duration_s, s.period_s)) return err;
  if (!bounds::td_step_ok(s.td_speed_factor_radps, s.period_s)) {
    return cfg::td_step_error(s.td_speed_factor_radps, s.period_s);
  }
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

int scenario_from_options(const Options& opts, Scenario& out, const char* usage) {
  if (opts.has("--case") && opts.has("--scenario")) return usage_error("give --case or --scenario, not both", usage);
  if (!opts.has("--case") && !opts.has("--scenario")) return usage_error("missing --case", usage);
  if (opts.has("--scenario")) {
    std::string error;
    const std::optional<Scenario> s = load_scenario_file(opts.values.at("--scenario"), error);
    if (!s) return value_error(error);
    out = *s;
    return 0;
  }
  const std::string text = opts.values.at("--case");
  const std::optional<Scenario> s =
      (text == "1" || text == "2" || text == "3") ? paper_case(text[0] - '0') : std::nullopt;
  if (!s) return value_error("unknown case " + cfg::quoted(text) + " (expected 1, 2 or 3)");
  out = *s;
  return 0;
}

const char* const kSensingUsage =
    "  --sensors P    nmpc only: the vessels steer by their onboard estimator fed by simulated sensors\n"
    "                 (docs/sensing.md): ideal (default: the exact state, the article's), rtk, sbas, or a\n"
    "                 profile file\n"
    "  --sensor-seed S  the sensors' random sequence, 0 to 2147483647 (default 1)\n"
    "  --gnss-outage START,DURATION  every vessel's GNSS (position, COG, SOG) silent from START s for\n"
    "                 DURATION s (needs --sensors other than ideal)\n";

std::optional<std::string> sensing_from_options(const Options& opts, std::optional<SensingOptions>& out) {
  out.reset();
  const std::string name = opts.has("--sensors") ? opts.values.at("--sensors") : "ideal";
  std::optional<plant::SensorProfile> profile;
  std::string error;
  if (!sensing_profile(name, profile, error)) return error;
  if (!profile) {
    if (opts.has("--sensor-seed") || opts.has("--gnss-outage")) {
      return std::string("--sensor-seed and --gnss-outage need --sensors other than ideal");
    }
    return std::nullopt;
  }
  SensingOptions s;
  s.name = name;
  s.profile = *profile;
  if (opts.has("--sensor-seed")) {
    long seed = 0;
    if (auto err = parse_count("--sensor-seed", opts.values.at("--sensor-seed"), bounds::kSeed, seed)) return err;
    s.seed = static_cast<std::uint64_t>(seed);
  }
  if (opts.has("--gnss-outage")) {
    std::vector<double> v;
    const std::string& text = opts.values.at("--gnss-outage");
    if (!cfg::parse_numbers(text, v) || v.size() != 2 || !(v[0] >= 0.0) || !(v[1] > 0.0) || v[0] + v[1] > 86400.0) {
      return "--gnss-outage: expected START,DURATION with START >= 0, DURATION > 0 and their sum <= 86400 s, got " +
             cfg::quoted(text);
    }
    s.gnss_outage_start_s = v[0];
    s.gnss_outage_end_s = v[0] + v[1];
  }
  out = s;
  return std::nullopt;
}

}  // namespace usv::sim
