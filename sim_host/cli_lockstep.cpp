// usv-sim lockstep and usv-sim firmware-config (docs/firmware.md).
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "cli_lockstep.hpp"
#include "common/input_bounds.hpp"
#include "firmware_configs.hpp"
#include "hil_runner.hpp"
#include "key_value_file.hpp"
#include "lockstep_method.hpp"
#include "lockstep_soak.hpp"
#include "result_files.hpp"

namespace usv::sim {

namespace {

std::uint64_t (*g_allocation_count)() = nullptr;

constexpr const char* kLockstepUsage =
    "usage: usv-sim lockstep {--case {1|2|3} | --scenario FILE} [--out DIR] [--fault SPEC]... [--seed S]\n"
    "                        [--link SPEC] [--random-faults SEED [--fault-every S]] [--duration S] [--band M]\n"
    "                        [--quiet] [--sensors P [--sensor-seed S] [--gnss-outage START,DURATION]]\n"
    "\n"
    "  Runs the firmware's loop of every vessel against the simulated plants, every vessel on its\n"
    "  own in-memory CAN bus and the authenticated fleet link between them, on a simulated clock\n"
    "  (deterministic). Writes timeseries.csv, metrics.json (with the link's counters) and\n"
    "  status.csv (every status frame) to DIR (default results/lockstep).\n"
    "  --link SPEC    the fleet link's impairment (docs/link.md): 'ideal' (default), or\n"
    "                 delay=S,jitter=S,loss=P,burst=N,dup=P,reorder=P,corrupt=P,blackout=START:END\n"
    "  --fault SPEC   inject a fault (repeatable); times in s, VESSEL 0..2 (default all):\n"
    "                   drop:PERCENT[:START:DURATION]       drop frames\n"
    "                   corrupt:PERCENT[:START:DURATION]    flip one bit in frames to the vessels\n"
    "                   duplicate-fast:PERCENT[:START:DURATION]  duplicate fast-packet frames\n"
    "                   gnss-outage:START:DURATION[:VESSEL]      no position frames\n"
    "                   attitude-outage:START:DURATION[:VESSEL]  no attitude frames\n"
    "                   leader-outage:START:DURATION        the leader's datagrams do not reach the followers\n"
    "                   link-forge:START:DURATION           forged datagrams on the air (wrong key, bit\n"
    "                                                       flipped, truncated, stranger, insider's wrong role)\n"
    "                   link-replay:START:DURATION          the leader's datagrams recorded and sent again\n"
    "                   link-blackout:START:DURATION        the whole fleet link is silent\n"
    "                   unknown-source:START:DURATION       wild sensor frames from address 126\n"
    "                   nan:START:DURATION[:VESSEL]         position and attitude not available\n"
    "  --seed S       random seed of the bus faults and the link (default 1)\n"
    "  --random-faults SEED  soak: one random fault (kind, 2-10 s, vessel, 1-10 %) every --fault-every\n"
    "                 seconds (default 60) from 30 s on; writes faults.csv and exits 1 unless every\n"
    "                 fault was followed by recovery (all vessels in the band and tracking within 20 s\n"
    "                 plus its duration after its end), no command was non-finite and no loop cycle\n"
    "                 after the first allocated\n"
    "  --duration S   run length (default: the case's)\n"
    "  --band M       convergence band in metres (default 0.5)\n"
    "  --quiet        do not print the table\n";

constexpr const char* kFirmwareConfigUsage =
    "usage: usv-sim firmware-config {--case {1|2|3} | --scenario FILE} --vessel {0..N} [--variant {ours|article}]\n"
    "                               [--sensors P [--hil]]\n"
    "\n"
    "  Prints the usv-fw configuration of one vessel of a case or scenario (the files in\n"
    "  firmware/config/); N is the scenario's number of followers.\n"
    "  --sensors P    add estimator = on and the estimator.* keys of sensor profile P (rtk, sbas or a\n"
    "                 profile file; docs/sensing.md), as usv-sim lockstep --sensors P configures them\n"
    "  --hil          for usv-sim hil --sensors P: each declared latency less the HIL's 10 ms\n"
    "                 publication lead (docs/hil.md)\n";

}  // namespace

int command_lockstep(int argc, char** argv) {
  // --fault may repeat: take its values out before the common parser (which refuses repeats).
  std::vector<std::string> fault_specs;
  std::vector<char*> rest = {argv[0], argv[1]};
  for (int k = 2; k < argc; ++k) {
    if (std::strcmp(argv[k], "--fault") == 0) {
      if (k + 1 >= argc) return usage_error("option --fault needs a value", kLockstepUsage);
      fault_specs.emplace_back(argv[++k]);
    } else if (std::strncmp(argv[k], "--fault=", 8) == 0) {
      fault_specs.emplace_back(argv[k] + 8);
    } else {
      rest.push_back(argv[k]);
    }
  }
  Options opts;
  if (auto err = parse_options(static_cast<int>(rest.size()), rest.data(), 2,
                               {"--case", "--scenario", "--out", "--seed", "--duration", "--band", "--random-faults",
                                "--fault-every", "--link", "--sensors", "--sensor-seed", "--gnss-outage"},
                               {"--help", "-h", "--quiet"}, opts)) {
    return usage_error(*err, kLockstepUsage);
  }
  if (opts.has("--help") || opts.has("-h")) {
    std::fputs(kLockstepUsage, stdout);
    std::fputs(kSensingUsage, stdout);
    std::fputs("                 (lockstep: each firmware runs its estimator on the standard sensor set, no\n"
               "                 130578 and no 128259 unless the profile fits a log)\n",
               stdout);
    return 0;
  }
  if (opts.has("--fault-every") && !opts.has("--random-faults")) {
    return usage_error("--fault-every needs --random-faults", kLockstepUsage);
  }
  Scenario scenario;
  if (const int rc = scenario_from_options(opts, scenario, kLockstepUsage)) return rc;
  if (auto err = apply_common(opts, scenario)) return value_error(*err);
  LockstepOptions options;
  for (const std::string& spec : fault_specs) {
    std::string error;
    const std::optional<LockstepFault> f = parse_fault(spec, error);
    if (!f) return value_error(error);
    options.faults.push_back(*f);
  }
  if (opts.has("--seed")) {
    long seed = 0;
    if (auto err = parse_count("--seed", opts.values.at("--seed"), bounds::kSeed, seed)) return value_error(*err);
    options.seed = static_cast<std::uint64_t>(seed);
  }
  {
    std::optional<hal::LinkImpairment> link;
    std::uint64_t unused_seed = 0;
    if (auto err = link_from_options(opts, link, options.link_spec, unused_seed)) return value_error(*err);
    if (link) options.link = *link;
  }
  if (auto err = sensing_from_options(opts, options.sensing)) return value_error(*err);
  const bool soak = opts.has("--random-faults");
  SoakSettings soak_settings;
  if (soak) {
    long seed = 0;
    if (auto err = parse_count("--random-faults", opts.values.at("--random-faults"), bounds::kSeed, seed)) {
      return value_error(*err);
    }
    soak_settings.seed = static_cast<std::uint64_t>(seed);
    if (opts.has("--fault-every")) {
      // A fault of up to 10 s, its recovery of 20 s plus its duration, and 10 s of tracking to judge it by.
      const bounds::Range every{2.0 * soak_settings.max_duration_s + soak_settings.recovery_s + 10.0,
                                bounds::kDurationS.max};
      if (auto err = parse_real("--fault-every", opts.values.at("--fault-every"), every, soak_settings.every_s)) {
        return value_error(*err + " (a fault of up to 10 s, its recovery of 20 s plus its duration, and 10 s of "
                                  "tracking to judge it by)");
      }
    }
    const std::vector<LockstepFault> schedule = random_fault_schedule(soak_settings, scenario.duration_s);
    if (schedule.empty()) return value_error("--random-faults: the run is too short for one fault (>= 70 s)");
    options.faults.insert(options.faults.end(), schedule.begin(), schedule.end());
  }
  options.allocation_count = g_allocation_count;
  const std::filesystem::path out_dir = opts.has("--out") ? opts.values.at("--out") : "results/lockstep";
  std::string error;
  if (!prepare_output_dir(out_dir, error)) return value_error(error);
  LockstepMethod method(options);
  const RunResult run = run_simulation(scenario, method);
  if (write_run(run, out_dir, error) != 0) {
    std::fprintf(stderr, "usv-sim: %s\n", error.c_str());
    return 1;
  }
  bool soak_ok = true;
  if (soak) {
    const std::vector<FaultOutcome> outcomes =
        fault_outcomes(run, method.status_history(), options.faults, scenario.band_m, soak_settings.recovery_s);
    std::string csv = "kind,percent,start_s,duration_s,vessel,recovered,recovered_after_s\n";
    long recovered = 0;
    for (const FaultOutcome& o : outcomes) {
      char line[160];
      std::snprintf(line, sizeof line, "%s,%.1f,%.1f,%.1f,%d,%d,%.1f\n", to_string(o.fault.kind), o.fault.percent,
                    o.fault.start_s, o.fault.duration_s, o.fault.vessel, o.recovered ? 1 : 0, o.recovered_after_s);
      csv += line;
      recovered += o.recovered ? 1 : 0;
    }
    if (!write_file_atomically(out_dir / "faults.csv", csv, error)) {
      std::fprintf(stderr, "usv-sim: %s\n", error.c_str());
      return 1;
    }
    long rejected = 0, allocations = 0;
    for (int i = 0; i < run.scenario.vessel_count(); ++i) {
      rejected += method.stats(i).commands_rejected;
      allocations += method.stats(i).heap_allocations_after_start;
    }
    soak_ok = recovered == static_cast<long>(outcomes.size()) && rejected == 0 && allocations == 0 && !run.diverged;
    std::printf("soak: %ld of %zu faults followed by recovery, %ld commands rejected, heap allocations after "
                "start-up %s: %s (%s)\n",
                recovered, outcomes.size(), rejected,
                g_allocation_count != nullptr ? std::to_string(allocations).c_str() : "not counted",
                soak_ok ? "PASS" : "FAIL", (out_dir / "faults.csv").c_str());
  }
  if (!opts.has("--quiet")) {
    std::fputs(metrics_table_text(run).c_str(), stdout);
    for (int i = 0; i < run.scenario.vessel_count(); ++i) {
      const LockstepVesselStats& st = method.stats(i);
      std::printf("%-10s failsafe entries %ld (%ld cycles), commands missing %ld, commands rejected %ld\n",
                  kVesselNames[i], st.failsafe_entries, st.failsafe_cycles, st.commands_missing,
                  st.commands_rejected);
    }
    std::printf("wrote %s, %s and %s\n", (out_dir / "timeseries.csv").c_str(), (out_dir / "metrics.json").c_str(),
                (out_dir / "status.csv").c_str());
  }
  return (run.diverged || !soak_ok) ? 1 : 0;
}

void set_allocation_counter(std::uint64_t (*count)()) { g_allocation_count = count; }

int command_firmware_config(int argc, char** argv) {
  Options opts;
  if (auto err = parse_options(argc, argv, 2, {"--case", "--scenario", "--vessel", "--variant", "--sensors"},
                               {"--help", "-h", "--hil"}, opts)) {
    return usage_error(*err, kFirmwareConfigUsage);
  }
  if (opts.has("--help") || opts.has("-h")) {
    std::fputs(kFirmwareConfigUsage, stdout);
    return 0;
  }
  if (!opts.has("--vessel")) return usage_error("missing --vessel", kFirmwareConfigUsage);
  Scenario scenario;
  if (const int rc = scenario_from_options(opts, scenario, kFirmwareConfigUsage)) return rc;
  const std::string v = opts.values.at("--vessel");
  long vessel = -1;
  if (!cfg::parse_integer(v, vessel) || vessel < 0 || vessel > scenario.followers) {
    return value_error("--vessel must be 0 (the leader) to " + std::to_string(scenario.followers) + " (followers = " +
                       std::to_string(scenario.followers) + "), got " + cfg::quoted(v));
  }
  bool article = false;
  if (opts.has("--variant")) {
    const std::string variant = opts.values.at("--variant");
    if (variant != "ours" && variant != "article") {
      return value_error("unknown variant " + cfg::quoted(variant) + " (expected ours or article)");
    }
    article = variant == "article";
  }
  std::optional<SensingOptions> sensing;
  if (auto err = sensing_from_options(opts, sensing)) return value_error(*err);
  if (opts.has("--sensors") && !sensing) return value_error("--sensors ideal needs no estimator keys: leave it out");
  if (opts.has("--hil") && !sensing) return value_error("--hil needs --sensors P");
  std::string text = firmware_config_text(scenario, static_cast<int>(vessel), article);
  if (opts.has("--hil")) {
    text = hil_firmware_config_text(scenario, static_cast<int>(vessel), sensing);
  } else if (sensing) {
    text += fw::estimator_config_text(declarations_for(sensing->profile));
  }
  std::fputs(text.c_str(), stdout);
  return 0;
}

}  // namespace usv::sim
