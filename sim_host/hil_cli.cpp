// usv-sim hil (docs/hil.md).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "common/input_bounds.hpp"
#include "hal/socketcan_bus.hpp"
#include "hil_runner.hpp"
#include "result_files.hpp"

namespace usv::sim {

namespace {

constexpr const char* kHilUsage =
    "usage: usv-sim hil --can IFACE[,IFACE...] {--case {1|2|3} | --scenario FILE} [--duration S] [--out DIR]\n"
    "                   [--band M] [--command-timeout S] [--wait-leader S] [--quiet]\n"
    "                   [--sensors P [--sensor-seed S] [--gnss-outage START,DURATION]]\n"
    "\n"
    "  Hardware-in-the-loop on SocketCAN (docs/hil.md): integrates the plants in real time (RK4\n"
    "  substeps as offline), publishes each vessel's sensor frames at 10 Hz and its GNSS time at 1 Hz\n"
    "  on its bus and applies the latest force command of each vessel's usv-fw (controller address\n"
    "  0x10 + i); the leader's trajectory goes between the usv-fw over their fleet link. Start it\n"
    "  first, then the followers' usv-fw, then the leader's: simulation time 0 is the leader's\n"
    "  first cycle. Writes timeseries.csv, metrics.json (with the frame counts), status.csv (every\n"
    "  status frame) and hil_truth.csv (every published sensor field with its wall-clock time) to\n"
    "  DIR (default results/hil).\n"
    "  --can IFACE[,...]    CAN interfaces: one per vessel in order (vcan0,vcan1,vcan2: every vessel\n"
    "                       on its own bus, as at sea), or one for all\n"
    "  --duration S         run length (default: the case's)\n"
    "  --command-timeout S  a command older than this is replaced by zero (default 0.5)\n"
    "  --wait-leader S      give up when the leader has sent no status frame after S (default 60)\n"
    "  --quiet              do not print the table\n"
    "  --sensors P          the vessels' simulated sensors (docs/sensing.md): ideal (default: the exact\n"
    "                       state at 10 Hz), rtk, sbas or a profile file; each sample goes out on its\n"
    "                       vessel's bus at the 10 ms tick it is received, from the offline run's\n"
    "                       sensor model and seeds. The usv-fw need estimator = on with the profile's\n"
    "                       keys: usv-sim firmware-config ... --sensors P --hil writes them\n"
    "  --sensor-seed S      the sensors' random sequence, 0 to 2147483647 (default 1)\n"
    "  --gnss-outage START,DURATION  every vessel's GNSS (position, COG, SOG) silent from START s for\n"
    "                       DURATION s (needs --sensors other than ideal)\n"
    "  Exit status: 0 done, 1 diverged or write error, 2 bad arguments or CAN interface missing/down.\n";

}  // namespace

int command_hil(int argc, char** argv) {
  Options opts;
  if (auto err = parse_options(argc, argv, 2,
                               {"--can", "--case", "--scenario", "--out", "--duration", "--band", "--command-timeout",
                                "--wait-leader", "--sensors", "--sensor-seed", "--gnss-outage"},
                               {"--help", "-h", "--quiet"}, opts)) {
    return usage_error(*err, kHilUsage);
  }
  if (opts.has("--help") || opts.has("-h")) {
    std::fputs(kHilUsage, stdout);
    return 0;
  }
  if (!opts.has("--can")) return usage_error("missing --can IFACE", kHilUsage);
  Scenario scenario;
  if (const int rc = scenario_from_options(opts, scenario, kHilUsage)) return rc;
  if (auto err = apply_common(opts, scenario)) return value_error(*err);
  HilOptions options;
  options.interface_name = opts.values.at("--can");
  options.quiet = opts.has("--quiet");
  if (opts.has("--command-timeout")) {
    if (auto err = parse_real("--command-timeout", opts.values.at("--command-timeout"), bounds::kCommandTimeoutS,
                              options.command_timeout_s)) {
      return value_error(*err);
    }
  }
  if (opts.has("--wait-leader")) {
    if (auto err = parse_real("--wait-leader", opts.values.at("--wait-leader"), bounds::kWaitLeaderS,
                              options.wait_leader_s)) {
      return value_error(*err);
    }
  }
  if (auto err = sensing_from_options(opts, options.sensing)) return value_error(*err);
  // The interfaces are inputs too: the output folder is created only once they are open.
  std::string error;
  std::vector<std::string> names;
  if (!split_hil_interfaces(options.interface_name, scenario.vessel_count(), names, error)) return value_error(error);
  std::vector<std::unique_ptr<hal::SocketCanBus>> buses;
  std::vector<hal::SocketCanBus*> sockets;
  for (const std::string& name : names) {
    buses.push_back(std::make_unique<hal::SocketCanBus>());
    if (!open_hil_bus(name, *buses.back(), error)) return value_error(error);
    sockets.push_back(buses.back().get());
  }
  const std::filesystem::path out_dir = opts.has("--out") ? opts.values.at("--out") : "results/hil";
  if (!prepare_output_dir(out_dir, error)) return value_error(error);

  RunResult run;
  HilCounters counters;
  std::vector<HilTruthRow> truth;
  std::vector<StatusRecord> status;
  if (!run_hil_on_socketcan(scenario, options, sockets, run, counters, truth, status, error)) {
    std::fprintf(stderr, "usv-sim: %s\n", error.c_str());
    return 2;
  }
  run.extra_files = {{"status.csv", status_csv(status)}, {"hil_truth.csv", hil_truth_csv(truth)}};
  if (write_run(run, out_dir, error) != 0) {
    std::fprintf(stderr, "usv-sim: %s\n", error.c_str());
    return 1;
  }
  if (!options.quiet) {
    std::fputs(metrics_table_text(run).c_str(), stdout);
    std::printf("frames sent %ld (busy %ld, errors %ld, down %ld), received %ld, rejected %ld, ignored %ld; "
                "overruns %ld, missed ticks %ld, max latency %.4f s\n",
                counters.frames_sent, counters.send_busy, counters.send_errors, counters.send_down,
                counters.frames_received, counters.frames_rejected, counters.frames_ignored, counters.overruns,
                counters.missed_ticks, counters.max_latency_s);
    std::printf("wrote %s\n", out_dir.c_str());
  }
  return run.diverged ? 1 : 0;
}

}  // namespace usv::sim
