#include "cli.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "cli_lockstep.hpp"
#include "common/input_bounds.hpp"
#include "formation_method.hpp"
#include "hil_runner.hpp"
#include "key_value_file.hpp"
#include "link_sweep.hpp"
#include "pid_tuning.hpp"
#include "plotting.hpp"
#include "result_files.hpp"
#include "simulation.hpp"
#include "scenario_file.hpp"
#include "sweep.hpp"

namespace usv::sim {

namespace {

constexpr const char* kMainUsage =
    "usage: usv-sim <command> [options]\n"
    "\n"
    "commands:\n"
    "  run     simulate one case with one method\n"
    "  paper   simulate the article's three cases with every method: tables and plots\n"
    "  sweep   robustness campaign: many randomized runs of one case, in parallel\n"
    "  tune-pid  search the PID baseline's gains (docs/pid.md)\n"
    "  lockstep  the firmware of every vessel against the plants, each on its own in-memory CAN bus,\n"
    "          the fleet link between them\n"
    "  link-sweep  the link-quality curve: follower MSSE and convergence against delay and loss\n"
    "  firmware-config  print one vessel's usv-fw configuration for a case\n"
    "  hil     hardware-in-the-loop: the plants in real time on a SocketCAN interface (docs/hil.md)\n"
    "  help    show this text\n"
    "\n"
    "Run 'usv-sim <command> --help' for the options of a command. A bad value (of an option, in a\n"
    "scenario file) is one line on stderr and exit 2, before anything is written (docs/scenarios.md).\n";

constexpr const char* kRunUsage =
    "usage: usv-sim run {--case {1|2|3} | --scenario FILE} --method {nmpc|pid} [--duration S] [--period S] [--band M]\n"
    "                   [--out DIR] [--disturbance-scale X] [--separation M] [--sweep-seed S --sweep-index I]\n"
    "                   [--variant {ours|article}] [--no-observer] [--observer-gain X] [--dump-qp FILE]\n"
    "                   [--link SPEC [--link-seed S]] [--sensors P [--sensor-seed S] [--gnss-outage START,DURATION]]\n"
    "\n"
    "  --case N       1 straight line, 2 circle, 3 sine (paper.md section 6)\n"
    "  --scenario FILE  a scenario file instead (docs/scenarios.md; the cases ship in sim_host/scenarios/)\n"
    "  --method M     nmpc (Method 1, the QIH-MPC) or pid (Method 2)\n"
    "  --duration S   run length in (0, 86400] s, at most 1000000 periods (default: the case's, 100 or 160)\n"
    "  --period S     control period h in [0.01, 1] s (default 0.1; the plant substep is <= 10 ms)\n"
    "  --band M       convergence band eps in (0, 1000) m (default 0.5)\n"
    "  --disturbance-scale X  multiply the disturbances of paper.md section 6 by X in [0, 10] (default 1)\n"
    "  --separation M d_safe of the separation rows in [0, 50] m, centre to centre (scenario key separation_m,\n"
    "                 default 2.5; 0: no rows, the article's method alone; docs/separation.md)\n"
    "  --out DIR      folder for timeseries.csv and metrics.json (default results/run)\n"
    "  --quiet        do not print the table\n"
    "  --variant V    nmpc only: ours (default) or article, the article's literal choices (docs/mpc.md)\n"
    "  --no-observer  nmpc only: run without the disturbance observer (d_hat = 0)\n"
    "  --observer-gain X  nmpc only: observer gains lambda1, lambda2 = X times Table 2's, X in [0.001, 100]\n"
    "                 (default: 3 ours, 1.5 ours with --sensors, 1 article)\n"
    "  --dump-qp FILE nmpc only: write every QP solved, in the text format of docs/qp.md\n"
    "  --link SPEC    nmpc only: the leader's trajectory and every vessel's beacon go through the\n"
    "                 authenticated fleet link, impaired as SPEC says (docs/link.md): 'ideal', or\n"
    "                 delay=S,jitter=S,loss=P,burst=N,dup=P,reorder=P,corrupt=P,blackout=START:END\n"
    "                 (default: the followers read the leader's broadcast directly, as the article)\n"
    "  --link-seed S  the link's random sequence (default 1)\n"
    "  --sweep-seed S --sweep-index I  run variation I of the sweep campaign S (what 'sweep --emit-jobs' prints)\n";

constexpr const char* kSweepUsage =
    "usage: usv-sim sweep {--case {1|2|3} | --scenario FILE} [--method {nmpc|pid}] [--runs N] [--seed S]\n"
    "                     [--threads T] [--json] [--emit-jobs] [--out DIR] [--link SPEC [--link-seed S]]\n"
    "\n"
    "  Runs N variations of a case or scenario (any fleet size): initial positions within +-10 m and\n"
    "  headings within +-pi of the nominal, disturbance scale 0 to 1.5, control period 0.05, 0.1 or\n"
    "  0.2 s, formation offsets mirrored or not (docs/sweep.md). Reports the fraction of runs in which every vessel converged and the MSSE\n"
    "  distribution per vessel.\n"
    "  --method M     nmpc (default) or pid\n"
    "  --runs N       number of runs, 1 to 1000000 (default 200)\n"
    "  --seed S       campaign seed (default 1)\n"
    "  --threads T    worker threads (default: all cores)\n"
    "  --json         print the summary as one JSON object\n"
    "  --emit-jobs    print one 'usv-sim run' command a line instead of running (for GNU parallel, Slurm)\n"
    "  --out DIR      with --emit-jobs: the folder the jobs write to (default results/sweep)\n"
    "  --link SPEC    nmpc only: every run through the impaired fleet link, as 'run --link' (docs/link.md)\n"
    "  --link-seed S  run I uses the link sequence S + I (default S = 1)\n";

constexpr const char* kPaperUsage =
    "usage: usv-sim paper [--out DIR] [--period S] [--band M] [--no-plots]\n"
    "\n"
    "  --out DIR      output folder (default results): metrics.json, tables.md, case<N>_<method>/, PNG figures\n"
    "  --period S     control period h in [0.01, 1] s (default 0.1)\n"
    "  --band M       convergence band eps in (0, 1000) m (default 0.5)\n"
    "  --no-plots     write the data and tables only\n";

constexpr const char* kTuneUsage =
    "usage: usv-sim tune-pid [--iterations N] [--seed S] [--period S] [--search SET] [--set LIST] [--threads T]\n"
    "\n"
    "  Random search ((1+1) evolution strategy) of the PID gains from the shipped defaults over the\n"
    "  three cases; prints the best gains as JSON and their figures per vessel. Objective: docs/pid.md.\n"
    "  --iterations N   candidate gain sets to try (default 400; 0: evaluate the start only)\n"
    "  --seed S         random seed (default 1)\n"
    "  --period S       control period h in [0.01, 1] s (default 0.1)\n"
    "  --search SET     gains to move: all (default), leader, followers (followers' trackers and slot reference)\n"
    "  --set LIST       start from the shipped gains with NAME=VALUE[,NAME=VALUE...] changed; NAME as in\n"
    "                   the printed JSON (leader.surge_kp_ps, follower.lookahead_m, heading_switch_blend_m, ...),\n"
    "                   VALUE a finite number >= 0. A switch width that is 0 at the start is not searched.\n"
    "  --threads T      1 (default) or 2: the three cases of one evaluation on T threads\n";

int command_run(int argc, char** argv) {
  Options opts;
  if (auto err = parse_options(argc, argv, 2,
                               {"--case", "--scenario", "--method", "--duration", "--period", "--band", "--out", "--variant",
                                "--observer-gain", "--dump-qp", "--disturbance-scale", "--sweep-seed", "--sweep-index",
                                "--link", "--link-seed", "--separation", "--sensors", "--sensor-seed", "--gnss-outage"},
                               {"--help", "-h", "--quiet", "--no-observer"}, opts)) {
    return usage_error(*err, kRunUsage);
  }
  if (opts.has("--help") || opts.has("-h")) {
    std::fputs(kRunUsage, stdout);
    std::fputs(kSensingUsage, stdout);
    return 0;
  }
  if (!opts.has("--method")) return usage_error("missing --method", kRunUsage);
  if (opts.has("--sweep-seed") != opts.has("--sweep-index")) {
    return usage_error("--sweep-seed and --sweep-index go together", kRunUsage);
  }
  const std::string method_name = opts.values.at("--method");
  if (method_name == "pid" &&
      (opts.has("--variant") || opts.has("--no-observer") || opts.has("--observer-gain") || opts.has("--dump-qp") ||
       opts.has("--link") || opts.has("--link-seed") || opts.has("--sensors") || opts.has("--sensor-seed") ||
       opts.has("--gnss-outage"))) {
    return usage_error(
        "--variant, --no-observer, --observer-gain, --dump-qp, --link and --sensors apply to --method nmpc only",
        kRunUsage);
  }
  if (opts.has("--link-seed") && !opts.has("--link")) return usage_error("--link-seed needs --link", kRunUsage);
  Scenario scenario;
  if (const int rc = scenario_from_options(opts, scenario, kRunUsage)) return rc;
  if (method_name != "nmpc" && method_name != "pid") {
    return value_error("unknown method " + cfg::quoted(method_name) + " (expected nmpc or pid)");
  }
  MethodOptions method_options;
  if (opts.has("--variant")) {
    const std::string v = opts.values.at("--variant");
    if (v != "ours" && v != "article") return value_error("unknown variant " + cfg::quoted(v) + " (expected ours or article)");
    method_options.nmpc_variant = v == "ours" ? 0 : 1;
  }
  method_options.use_observer = !opts.has("--no-observer");
  if (opts.has("--observer-gain")) {
    double scale = 1.0;
    if (auto err = parse_real("--observer-gain", opts.values.at("--observer-gain"), bounds::kObserverGainScale, scale)) {
      return value_error(*err);
    }
    method_options.observer_gain_scale = scale;
  }
  if (auto err = link_from_options(opts, method_options.link, method_options.link_spec, method_options.link_seed)) {
    return value_error(*err);
  }
  if (auto err = sensing_from_options(opts, method_options.sensing)) return value_error(*err);
  if (auto err = apply_common(opts, scenario)) return value_error(*err);
  if (opts.has("--disturbance-scale")) {
    if (auto err = parse_real("--disturbance-scale", opts.values.at("--disturbance-scale"), bounds::kDisturbanceScale,
                              scenario.disturbance.scale)) {
      return value_error(*err);
    }
  }
  if (opts.has("--separation")) {
    if (auto err = parse_real("--separation", opts.values.at("--separation"), bounds::kSeparationM, scenario.separation_m)) {
      return value_error(*err);
    }
  }
  if (opts.has("--sweep-seed")) {
    long seed = 0;
    long index = 0;
    if (auto err = parse_count("--sweep-seed", opts.values.at("--sweep-seed"), bounds::kSeed, seed)) {
      return value_error(*err);
    }
    if (auto err = parse_count("--sweep-index", opts.values.at("--sweep-index"), bounds::kSweepIndex, index)) {
      return value_error(*err);
    }
    scenario = apply_variation(scenario, sweep_variation(scenario, static_cast<std::uint64_t>(seed), static_cast<int>(index)));
    if (auto err = combination_error(scenario)) return value_error("--sweep-index (its period): " + *err);
  }
  // Every value is good: only now is anything created on disk.
  const std::filesystem::path out_dir = opts.has("--out") ? opts.values.at("--out") : "results/run";
  std::filesystem::path dump_path;
  if (opts.has("--dump-qp")) {
    dump_path = opts.values.at("--dump-qp");
    const std::filesystem::path parent = dump_path.has_parent_path() ? dump_path.parent_path() : ".";
    std::error_code ec;
    if (!std::filesystem::is_directory(parent, ec)) {
      return value_error("--dump-qp: " + cfg::quoted(parent.string()) + " is not a folder");
    }
  }
  std::string error;
  if (!prepare_output_dir(out_dir, error)) return value_error(error);
  std::ofstream dump;
  if (opts.has("--dump-qp")) {
    dump.open(dump_path.string() + ".partial", std::ios::trunc);
    if (!dump) return value_error("cannot write --dump-qp file " + dump_path.string());
    method_options.qp_dump = &dump;
  }
  std::unique_ptr<FormationMethod> method = make_method(method_name, method_options);

  const RunResult run = run_simulation(scenario, *method);
  if (write_run(run, out_dir, error) != 0) {
    std::fprintf(stderr, "usv-sim: %s\n", error.c_str());
    return 1;
  }
  if (dump.is_open()) {
    dump.close();
    std::error_code ec;
    std::filesystem::rename(dump_path.string() + ".partial", dump_path, ec);
    if (!dump || ec) {
      std::fprintf(stderr, "usv-sim: cannot write %s\n", dump_path.c_str());
      return 1;
    }
  }
  if (!opts.has("--quiet")) {
    std::fputs(metrics_table_text(run).c_str(), stdout);
    std::printf("wrote %s and %s\n", (out_dir / "timeseries.csv").c_str(), (out_dir / "metrics.json").c_str());
  }
  return run.diverged ? 1 : 0;
}

int command_paper(int argc, char** argv) {
  Options opts;
  if (auto err = parse_options(argc, argv, 2, {"--out", "--period", "--band", "--sensors", "--sensor-seed", "--gnss-outage"},
                               {"--help", "-h", "--no-plots"}, opts)) {
    return usage_error(*err, kPaperUsage);
  }
  if (opts.has("--help") || opts.has("-h")) {
    std::fputs(kPaperUsage, stdout);
    std::fputs(kSensingUsage, stdout);
    std::fputs("                 (paper: Method 1 only; the PID baseline keeps the exact state)\n", stdout);
    return 0;
  }
  MethodOptions method_options;
  if (auto err = sensing_from_options(opts, method_options.sensing)) return value_error(*err);
  std::vector<Scenario> scenarios;
  for (int c = 1; c <= 3; ++c) {
    Scenario s = *paper_case(c);
    if (auto err = apply_common(opts, s)) return value_error(*err);
    scenarios.push_back(s);
  }
  const std::filesystem::path out_dir = opts.has("--out") ? opts.values.at("--out") : "results";
  std::string error;
  if (!prepare_output_dir(out_dir, error)) return value_error(error);

  std::vector<std::unique_ptr<RunResult>> runs;
  for (const Scenario& s : scenarios) {
    for (const char* name : available_methods()) {
      std::unique_ptr<FormationMethod> method = make_method(name, method_options);
      runs.push_back(std::make_unique<RunResult>(run_simulation(s, *method)));
      const RunResult& run = *runs.back();
      const std::filesystem::path run_dir = out_dir / ("case" + std::to_string(s.case_id) + "_" + run.method);
      if (!prepare_output_dir(run_dir, error) || write_run(run, run_dir, error) != 0) {
        std::fprintf(stderr, "usv-sim: %s\n", error.c_str());
        return 1;
      }
      std::fputs(metrics_table_text(run).c_str(), stdout);
      std::fputs("\n", stdout);
    }
  }
  std::vector<const RunResult*> views;
  for (const auto& r : runs) views.push_back(r.get());
  if (!write_file_atomically(out_dir / "metrics.json", runs_metrics_json(views), error) ||
      !write_file_atomically(out_dir / "tables.md", paper_tables_markdown(views), error)) {
    std::fprintf(stderr, "usv-sim: %s\n", error.c_str());
    return 1;
  }
  std::printf("wrote %s and %s\n", (out_dir / "metrics.json").c_str(), (out_dir / "tables.md").c_str());
  if (!opts.has("--no-plots")) {
    std::string message;
    if (plot_paper_results(out_dir, message)) {
      std::printf("wrote the figures to %s\n", out_dir.c_str());
    } else {
      std::printf("%s\n", message.c_str());
    }
  }
  return 0;
}

int command_sweep(int argc, char** argv) {
  Options opts;
  if (auto err = parse_options(argc, argv, 2,
                               {"--case", "--scenario", "--method", "--runs", "--seed", "--threads", "--out", "--link",
                                "--link-seed", "--sensors", "--sensor-seed", "--gnss-outage"},
                               {"--help", "-h", "--json", "--emit-jobs"}, opts)) {
    return usage_error(*err, kSweepUsage);
  }
  if (opts.has("--help") || opts.has("-h")) {
    std::fputs(kSweepUsage, stdout);
    std::fputs(kSensingUsage, stdout);
    std::fputs("                 (sweep: run I uses the sensor sequence S + I)\n", stdout);
    return 0;
  }
  if (opts.has("--out") && !opts.has("--emit-jobs")) return usage_error("--out goes with --emit-jobs", kSweepUsage);
  Scenario base;
  if (const int rc = scenario_from_options(opts, base, kSweepUsage)) return rc;
  const int case_id = base.case_id;
  const std::string method = opts.has("--method") ? opts.values.at("--method") : "nmpc";
  if (method != "nmpc" && method != "pid") {
    return value_error("unknown method " + cfg::quoted(method) + " (expected nmpc or pid)");
  }
  if (method == "pid" && (opts.has("--link") || opts.has("--link-seed") || opts.has("--sensors") ||
                          opts.has("--sensor-seed") || opts.has("--gnss-outage"))) {
    return usage_error("--link and --sensors apply to --method nmpc only", kSweepUsage);
  }
  if (opts.has("--link-seed") && !opts.has("--link")) return usage_error("--link-seed needs --link", kSweepUsage);
  MethodOptions method_options;
  if (auto err = link_from_options(opts, method_options.link, method_options.link_spec, method_options.link_seed)) {
    return value_error(*err);
  }
  if (auto err = sensing_from_options(opts, method_options.sensing)) return value_error(*err);
  long runs = 200;
  long seed = 1;
  long threads = 0;
  if (opts.has("--runs")) {
    if (auto err = parse_count("--runs", opts.values.at("--runs"), bounds::kSweepRuns, runs)) return value_error(*err);
  }
  if (opts.has("--seed")) {
    if (auto err = parse_count("--seed", opts.values.at("--seed"), bounds::kSeed, seed)) return value_error(*err);
  }
  if (opts.has("--threads")) {
    if (auto err = parse_count("--threads", opts.values.at("--threads"), bounds::kThreads, threads)) {
      return value_error(*err);
    }
  }
  if (opts.has("--emit-jobs")) {
    const std::string out = opts.has("--out") ? opts.values.at("--out") : "results/sweep";
    for (long i = 0; i < runs; ++i) {
      const std::string what = opts.has("--scenario") ? "--scenario " + opts.values.at("--scenario")
                                                      : "--case " + std::to_string(case_id);
      const std::string link =
          method_options.link ? " --link " + method_options.link_spec + " --link-seed " +
                                    std::to_string(sweep_link_seed(method_options.link_seed, static_cast<int>(i)))
                              : "";
      const std::string sensors =
          method_options.sensing
              ? " --sensors " + method_options.sensing->name + " --sensor-seed " +
                    std::to_string(sweep_link_seed(method_options.sensing->seed, static_cast<int>(i))) +
                    (opts.has("--gnss-outage") ? " --gnss-outage " + opts.values.at("--gnss-outage") : "")
              : "";
      std::printf("usv-sim run %s --method %s --sweep-seed %ld --sweep-index %ld%s%s --quiet --out %s/run%06ld\n",
                  what.c_str(), method.c_str(), seed, i, link.c_str(), sensors.c_str(), out.c_str(), i);
    }
    return 0;
  }
  const std::vector<SweepRun> results =
      run_sweep(base, method, static_cast<std::uint64_t>(seed), static_cast<int>(runs),
                static_cast<int>(threads), method_options);
  const std::string json =
      sweep_summary_json(case_id, method, static_cast<std::uint64_t>(seed), safe_distance_m(base), results,
                         method_options.sensing ? method_options.sensing->name : "ideal");
  if (opts.has("--json")) {
    std::printf("%s\n", json.c_str());
  } else {
    int converged = 0;
    for (const SweepRun& r : results) converged += r.all_converged ? 1 : 0;
    std::printf("case %d, method %s, seed %ld: %d of %ld runs converged (every vessel inside the band at the end)\n%s\n",
                case_id, method.c_str(), seed, converged, runs, json.c_str());
  }
  return 0;
}

int command_tune(int argc, char** argv) {
  Options opts;
  if (auto err = parse_options(argc, argv, 2, {"--iterations", "--seed", "--period", "--search", "--set", "--threads"},
                               {"--help", "-h"}, opts)) {
    return usage_error(*err, kTuneUsage);
  }
  if (opts.has("--help") || opts.has("-h")) {
    std::fputs(kTuneUsage, stdout);
    return 0;
  }
  PidTuningSettings settings;
  long value = 0;
  if (opts.has("--iterations")) {
    if (auto err = parse_count("--iterations", opts.values.at("--iterations"), bounds::kTuneIterations, value)) {
      return value_error(*err);
    }
    settings.iterations = static_cast<int>(value);
  }
  if (opts.has("--seed")) {
    if (auto err = parse_count("--seed", opts.values.at("--seed"), bounds::kSeed, value)) {
      return value_error(*err);
    }
    settings.seed = static_cast<std::uint64_t>(value);
  }
  if (opts.has("--period")) {
    if (auto err = parse_real("--period", opts.values.at("--period"), bounds::kPeriodS, settings.period_s)) {
      return value_error(*err);
    }
  }
  if (opts.has("--search")) {
    const std::string& set = opts.values.at("--search");
    if (set == "all") {
      settings.search = PidSearchSet::kAll;
    } else if (set == "leader") {
      settings.search = PidSearchSet::kLeader;
    } else if (set == "followers") {
      settings.search = PidSearchSet::kFollowers;
    } else {
      return value_error("--search: expected all, leader or followers, got '" + set + "'");
    }
  }
  if (opts.has("--threads")) {
    if (auto err = parse_count("--threads", opts.values.at("--threads"), bounds::IntRange{1, 2}, value)) {
      return value_error(*err);
    }
    settings.threads = static_cast<int>(value);
  }
  PidFormationGains start;
  if (opts.has("--set")) {
    const std::string& list = opts.values.at("--set");
    std::size_t pos = 0;
    while (pos <= list.size()) {
      const std::size_t comma = std::min(list.find(',', pos), list.size());
      const std::string item = list.substr(pos, comma - pos);
      const std::size_t eq = item.find('=');
      if (eq == std::string::npos || eq == 0) {
        return value_error("--set: expected NAME=VALUE, got '" + item + "'");
      }
      const std::string name = item.substr(0, eq);
      double v = 0.0;
      if (auto err = parse_real("--set " + name, item.substr(eq + 1), bounds::Range{0.0, 1e6}, v)) {
        return value_error(*err);
      }
      if (!set_pid_gain(start, name, v)) {
        return value_error("--set: unknown gain '" + name + "' (names as in the printed JSON)");
      }
      pos = comma + 1;
    }
  }
  const PidTuningResult result = tune_pid_gains(start, settings, true);
  std::printf("best objective %.4f after %d evaluations\n%s\n", result.best.objective, result.evaluations,
              pid_gains_json(result.gains).c_str());
  for (int k = 0; k < 9; ++k) {
    const VesselMetrics& m = result.best.metrics[static_cast<std::size_t>(k)];
    const int c = k / 3 + 1;
    std::array<char, 32> conv{};
    (void)std::snprintf(conv.data(), conv.size(), "%.1f", m.converged ? *m.convergence_s : 0.0);
    std::printf("case %d %-9s MSSE %.3f m  RMSE %.3f m  conv. %s s (article %.1f, limit %.2f)  overshoot %.3f m\n", c,
                kVesselNames[k % 3], m.msse_m, m.rmse_m, m.converged ? conv.data() : "never",
                article_pid_convergence_s(c, k % 3),
                1.5 * article_pid_convergence_s(c, k % 3), m.overshoot_m.value_or(0.0));
  }
  return 0;
}

}  // namespace

int usv_sim_main(int argc, char** argv) {
  if (argc < 2) {
    return usage_error("missing command", kMainUsage);
  }
  const std::string command = argv[1];
  if (command == "help" || command == "--help" || command == "-h") {
    std::fputs(kMainUsage, stdout);
    return 0;
  }
  if (command == "run") return command_run(argc, argv);
  if (command == "paper") return command_paper(argc, argv);
  if (command == "tune-pid") return command_tune(argc, argv);
  if (command == "sweep") return command_sweep(argc, argv);
  if (command == "lockstep") return command_lockstep(argc, argv);
  if (command == "firmware-config") return command_firmware_config(argc, argv);
  if (command == "hil") return command_hil(argc, argv);
  if (command == "link-sweep") return command_link_sweep(argc, argv);
  return usage_error("unknown command " + cfg::quoted(command), kMainUsage);
}

}  // namespace usv::sim
