// usv-fw: one vessel's controller on a CAN interface (docs/firmware.md).
#include <array>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include "bench_loop.hpp"
#include "can/pgn.hpp"
#include "common/input_bounds.hpp"
#include "firmware_config.hpp"
#include "hal/loop_timer.hpp"
#include "hal/monotonic_clock.hpp"
#include "hal/realtime.hpp"
#include "hal/socketcan_bus.hpp"
#include "hal/udp_fleet_link.hpp"
#include "key_value_file.hpp"
#include "link/key_file.hpp"
#include "vessel_app.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;  // NOLINT(cppcoreguidelines-avoid-non-const-global-variables): the signal handler can reach only a global

void on_signal(int /*signal_number*/) { g_stop = 1; }

const char* const kUsage =
    "usage: usv-fw --can IFACE --vessel {0..8} --config FILE [--cycles N] [--quiet]\n"
    "       usv-fw --bench-loop [--period S] [--seconds S] [--fifo PRIO] [--json]\n"
    "\n"
    "Runs one vessel's formation controller (vessel 0 leads) in a fixed-rate loop on the CAN\n"
    "interface IFACE (SocketCAN, e.g. can0 or vcan0): sensor frames in, force commands, the\n"
    "leader's trajectory broadcast and status frames out (docs/can.md, docs/firmware.md).\n"
    "\n"
    "  --can IFACE      CAN interface name\n"
    "  --vessel N       0 the leader, 1 to 8 a follower; must match the configuration's 'vessel'\n"
    "  --config FILE    configuration file (examples in firmware/config/)\n"
    "  --cycles N       stop after N cycles (default: run until SIGINT/SIGTERM)\n"
    "  --quiet          no start-up messages except errors\n"
    "  --help           this text\n"
    "\n"
    "--bench-loop runs the loop cycle of all three vessels of case 3 (compiled-in configurations,\n"
    "in-memory bus, simulated plants) every --period S (default 0.1) for --seconds S (default 10)\n"
    "on the real clock and prints the wake-up latency and compute-time distributions and the\n"
    "overruns (docs/benchmarks.md); --fifo PRIO runs it under SCHED_FIFO, --json prints JSON.\n"
    "\n"
    "SIGINT/SIGTERM: zero commands are sent, then exit 0. Bad arguments or configuration: exit 2.\n";

/// A malformed command line: the message and the usage, exit 2.
int usage_error(const std::string& message) {
  std::fprintf(stderr, "usv-fw: %s\n%s", usv::cfg::printable(message, 0).c_str(), kUsage);
  return 2;
}

/// A bad value (of an option, in the configuration): one line, exit 2.
int value_error(const std::string& message) {
  std::fprintf(stderr, "usv-fw: %s\n", usv::cfg::printable(message, 0).c_str());
  return 2;
}

bool parse_count(const char* text, const usv::bounds::IntRange& range, long& out) {
  long v = 0;
  if (!usv::cfg::parse_integer(text, v) || !usv::bounds::contains(range, v)) return false;
  out = v;
  return true;
}

bool parse_seconds(const char* text, const usv::bounds::Range& range, double& out) {
  double v = 0.0;
  if (!usv::cfg::parse_number(text, v) || usv::bounds::check(v, range) != usv::bounds::Check::kOk) return false;
  out = v;
  return true;
}

/// usv-fw --bench-loop [--period S] [--seconds S] [--fifo PRIO] [--json]
int bench_loop_main(int argc, char** argv) {
  usv::fw::BenchLoopOptions options;
  long fifo = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--bench-loop") continue;
    if (arg == "--json") {
      options.json = true;
    } else if ((arg == "--period" || arg == "--seconds" || arg == "--fifo") && i + 1 < argc) {
      const char* value = argv[++i];
      const bool ok = arg == "--period"    ? parse_seconds(value, usv::bounds::kPeriodS, options.period_s)
                      : arg == "--seconds" ? parse_seconds(value, usv::bounds::kDurationS, options.seconds)
                                           : parse_count(value, usv::bounds::kFifoPriority, fifo);
      if (!ok) {
        const std::string expected = arg == "--period"    ? "a number in " + usv::cfg::range_text(usv::bounds::kPeriodS)
                                     : arg == "--seconds" ? "a number in " + usv::cfg::range_text(usv::bounds::kDurationS)
                                                          : "a whole number in " +
                                                                usv::cfg::range_text(usv::bounds::kFifoPriority);
        std::string message = arg;
        message += ": expected ";
        message += expected;
        message += ", got ";
        message += usv::cfg::quoted(value);
        return value_error(message);
      }
    } else {
      return usage_error("--bench-loop: unknown or incomplete argument " + usv::cfg::quoted(arg));
    }
  }
  // Every cycle's timings are kept: the run length has the simulator's bound.
  if (usv::bounds::check_run_length(options.seconds, options.period_s) != usv::bounds::RunLength::kOk) {
    std::array<char, 160> buf{};
    (void)std::snprintf(buf.data(), buf.size(), "--seconds / --period = %g s / %g s: expected 1 to %.0f cycles",
                        options.seconds, options.period_s, usv::bounds::kMaxControlPeriods);
    return value_error(buf.data());
  }
  options.fifo_priority = static_cast<int>(fifo);
  return usv::fw::run_bench_loop(options, stdout);
}

/// The fleet link's key (docs/link.md, "Key file"): refused when group- or world-readable, never
/// printed; a file named relatively is beside the configuration. False with a one-line error.
bool load_fleet_key(const usv::fw::FirmwareConfig& config, const std::string& config_path, usv::link::FleetKey& key,
                    std::string& error) {
  if (usv::link::init_crypto() != usv::link::CryptoStatus::kOk) {
    error = "cannot initialise libsodium";
    return false;
  }
  std::filesystem::path key_path = config.link.key_file;
  if (key_path.is_relative()) key_path = std::filesystem::path(config_path).parent_path() / key_path;
  return usv::link::load_key_file(key_path.string(), key, error) == usv::link::KeyFileStatus::kOk;
}

/// The fleet link's UDP socket from the link.* keys; false with a one-line error.
bool open_fleet_link(const usv::fw::FirmwareConfig& config, usv::hal::UdpFleetLink& udp, std::string& error) {
  usv::hal::UdpLinkOptions options;
  options.bind_address = config.link.bind_address;
  options.port = config.link.port;
  options.peers = config.link.peers;
  options.multicast_group = config.link.multicast_group;
  options.multicast_port = config.link.multicast_port;
  if (udp.open(options, error)) return true;
  error = "fleet link: " + error;
  return false;
}

/// One line of the fleet link's counters at exit (docs/link.md, docs/hil.md): what it sent, and
/// each verdict on what it received.
void print_link_counters(const usv::fleet::FleetLinkClient& link, const usv::fw::LoopCounters& c) {
  const usv::link::ReceiverCounters& r = link.receiver_counters();
  (void)std::fprintf(stderr,
                     "usv-fw: link sent=%llu send_busy=%llu accepted=%llu malformed=%llu bad_mac=%llu "
                     "unknown_sender=%llu own_id=%llu wrong_role=%llu replayed=%llu too_old=%llu from_the_future=%llu "
                     "trajectories_taken=%llu degraded_cycles=%u\n",
                     static_cast<unsigned long long>(link.counters().sent),
                     static_cast<unsigned long long>(link.counters().send_busy),
                     static_cast<unsigned long long>(r.accepted), static_cast<unsigned long long>(r.malformed),
                     static_cast<unsigned long long>(r.bad_mac), static_cast<unsigned long long>(r.unknown_sender),
                     static_cast<unsigned long long>(r.own_id), static_cast<unsigned long long>(r.wrong_role),
                     static_cast<unsigned long long>(r.replayed), static_cast<unsigned long long>(r.too_old),
                     static_cast<unsigned long long>(r.from_the_future),
                     static_cast<unsigned long long>(link.counters().trajectories_taken), c.degraded_cycles);
}

/// The kernel filters: the PGNs the vessel reads.
usv::hal::SocketCanOptions can_options_for(const usv::fw::FirmwareConfig& config) {
  usv::hal::SocketCanOptions can_options;
  const std::array<std::uint32_t, 6> wanted = {usv::can::kPgnPositionRapid, usv::can::kPgnAttitude, usv::can::kPgnRateOfTurn,
                                  usv::can::kPgnSpeedComponents, usv::can::kPgnRollRate,
                                  usv::can::kPgnSystemTime};
  for (std::uint32_t pgn : wanted) can_options.pgns[static_cast<std::size_t>(can_options.pgn_count++)] = pgn;
  // The estimator's sensor set besides (docs/sensing.md): 129029 with the fix type, COG and SOG,
  // the compass, the paddle wheel. Without them the kernel filter drops them before the decoder.
  if (config.estimator) {
    const std::array<std::uint32_t, 4> estimator_pgns = {usv::can::kPgnGnssPositionData, usv::can::kPgnCogSogRapid,
                                                         usv::can::kPgnVesselHeading, usv::can::kPgnSpeedWater};
    for (std::uint32_t pgn : estimator_pgns) can_options.pgns[static_cast<std::size_t>(can_options.pgn_count++)] = pgn;
  }
  return can_options;
}

/// With `estimator = on`, one line of the estimator's counters at exit (docs/hil.md: the HIL test
/// reads it): totals over every measurement kind, the filter's own, and the fused count of the
/// kinds the standard sensor set must (position, COG) and must not (the logs) have fed it.
void print_estimator_counters(const usv::est::VesselEkf& ekf, const usv::fw::LoopCounters& c) {
  using usv::est::MeasurementKind;
  unsigned long long fused = 0;
  unsigned long long rejected = 0;
  unsigned long long resets = 0;
  unsigned long long refused = 0;
  for (int m = 0; m < usv::est::kMeasurementKindCount; ++m) {
    const usv::est::KindCounters& k = ekf.counters(static_cast<MeasurementKind>(m));
    fused += k.fused;
    rejected += k.rejected_by_gate;
    resets += k.resets;
    refused += k.refused_invalid + k.refused_too_old + k.refused_future + k.refused_buffer_full;
  }
  const auto fused_of = [&ekf](MeasurementKind k) { return static_cast<unsigned long long>(ekf.counters(k).fused); };
  (void)std::fprintf(stderr,
                     "usv-fw: estimator fused=%llu rejected_by_gate=%llu resets=%llu refused=%llu initializations=%u "
                     "divergence_resets=%u measurements_refused=%u position_north_fused=%llu cog_fused=%llu "
                     "speed_through_water_fused=%llu log_surge_fused=%llu log_sway_fused=%llu\n",
                     fused, rejected, resets, refused, ekf.filter_counters().initializations,
                     ekf.filter_counters().divergence_resets, c.measurements_refused,
                     fused_of(MeasurementKind::kPositionNorth), fused_of(MeasurementKind::kCourseOverGround),
                     fused_of(MeasurementKind::kSpeedThroughWater), fused_of(MeasurementKind::kLogSurge),
                     fused_of(MeasurementKind::kLogSway));
}

/// The lines usv-fw prints at exit (logs and the HIL test, docs/hil.md): the loop, the SocketCAN
/// driver and the fleet link.
void print_exit_report(const usv::fw::VesselApp& app, const usv::hal::LoopTimer& timer,
                       const usv::hal::SocketCanBus& bus) {
  const usv::fw::LoopCounters& c = app.counters();
  (void)std::fprintf(stderr, "usv-fw: stopped after %u cycles, %llu overruns, %u failsafe entries, zero commands sent\n",
                     c.cycles, static_cast<unsigned long long>(timer.stats().overruns), c.failsafe_entries);
  // One line of counters for logs and the HIL test (docs/hil.md): loop and SocketCAN driver.
  const usv::hal::SocketCanCounters& b = bus.counters();
  (void)std::fprintf(stderr,
                     "usv-fw: counters cycles=%u frames_received=%u frames_ignored=%u decode_errors=%u send_busy=%u "
                     "send_errors=%u failsafe_entries=%u bus_sent=%u bus_received=%u bus_tx_busy=%u bus_tx_errors=%u "
                     "bus_rx_errors=%u bus_reopen_attempts=%u max_latency_ns=%lld\n",
                     c.cycles, c.frames_received, c.frames_ignored, c.decode_errors, c.send_busy, c.send_errors,
                     c.failsafe_entries, b.sent, b.received, b.tx_busy, b.tx_errors, b.rx_errors, b.reopen_attempts,
                     static_cast<long long>(timer.stats().max_latency_ns));
  if (const auto& link = app.loop().link()) print_link_counters(*link, c);
  if (const usv::est::VesselEkf* ekf = app.loop().controller().estimator()) print_estimator_counters(*ekf, c);
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--bench-loop") == 0) return bench_loop_main(argc, argv);
  }
  std::string iface;
  std::string config_path;
  long vessel = -1;
  long cycles = 0;
  bool quiet = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--help" || arg == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (arg == "--quiet") {
      quiet = true;
    } else if (arg == "--can" || arg == "--vessel" || arg == "--config" || arg == "--cycles") {
      if (!has_value) return usage_error("option " + arg + " needs a value");
      const char* value = argv[++i];
      if (arg == "--can") {
        iface = value;
      } else if (arg == "--config") {
        config_path = value;
      } else if (arg == "--vessel") {
        if (!parse_count(value, usv::bounds::kVessel, vessel)) {
          return value_error("--vessel: expected 0 (the leader) to 8, got " + usv::cfg::quoted(value));
        }
      } else if (!parse_count(value, usv::bounds::kCycles, cycles)) {
        return value_error("--cycles: expected a whole number in " + usv::cfg::range_text(usv::bounds::kCycles) +
                           ", got " + usv::cfg::quoted(value));
      }
    } else {
      return usage_error("unknown argument " + usv::cfg::quoted(arg));
    }
  }
  if (iface.empty()) return usage_error("missing --can IFACE");
  if (vessel < 0) return usage_error("missing --vessel N");
  if (config_path.empty()) return usage_error("missing --config FILE");

  std::string error;
  const std::optional<usv::fw::FirmwareConfig> config = usv::fw::load_firmware_config(config_path, error);
  if (!config) return value_error(error);
  if (config->vessel != vessel) {
    return value_error(config_path + ": key 'vessel' is " + std::to_string(config->vessel) + " but --vessel is " +
                       std::to_string(vessel));
  }

  // The fleet link's key before any interface, then the CAN bus, then the link's socket.
  usv::link::FleetKey key;
  usv::hal::UdpFleetLink udp;
  const bool use_link = config->link.transport == usv::fw::LinkConfig::Transport::kUdp;
  if (use_link && !load_fleet_key(*config, config_path, key, error)) return value_error(error);
  const usv::hal::SocketCanOptions can_options = can_options_for(*config);
  usv::hal::SocketCanBus bus;
  if (!bus.open(iface, can_options, error)) return value_error(error);
  if (use_link) {
    if (!open_fleet_link(*config, udp, error)) return value_error(error);
  } else if (!quiet) {
    std::fprintf(stderr, "usv-fw: no fleet link (link.transport = none): %s\n",
                 config->is_leader() ? "the trajectory is not sent" : "no trajectory, the vessel stays in failsafe");
  }

  usv::hal::MonotonicClock clock;
  std::unique_ptr<usv::fw::VesselApp> app =
      usv::fw::VesselApp::create(*config, bus, clock, use_link ? &udp : nullptr, use_link ? &key : nullptr);

  usv::hal::RealtimeOptions rt;
  rt.lock_memory = config->realtime.lock_memory;
  rt.fifo_priority = config->realtime.fifo_priority;
  rt.cpu = config->realtime.cpu;
  const usv::hal::RealtimeReport report = usv::hal::setup_realtime(rt);
  usv::hal::print_realtime_report(report, stderr);

  if (std::signal(SIGINT, on_signal) == SIG_ERR || std::signal(SIGTERM, on_signal) == SIG_ERR) {
    // Without the handlers a stop would skip the zero commands: refuse to start.
    std::fprintf(stderr, "usv-fw: cannot install the SIGINT/SIGTERM handlers: %s\n", std::strerror(errno));
    return 1;
  }
  if (!quiet) {
    std::fprintf(stderr, "usv-fw: vessel %ld (%s) on %s, period %.3f s, horizon %d steps, %d moves\n", vessel,
                 config->is_leader() ? "leader" : "follower", iface.c_str(), config->control.period_s,
                 app->horizon().prediction_steps, app->horizon().control_moves);
  }

  usv::hal::LoopTimer timer(clock, static_cast<std::int64_t>(std::llround(config->control.period_s * 1e9)));
  usv::hal::LoopWake wake;
  bool reported_down = false;
  for (long n = 0; g_stop == 0 && (cycles == 0 || n < cycles); ++n) {
    if (!timer.wait_next(wake)) break;
    const bool down = !bus.is_open() && !bus.try_reopen();
    if (down && !reported_down) std::fprintf(stderr, "usv-fw: CAN interface %s is down; failsafe, retrying\n", iface.c_str());
    if (!down && reported_down) std::fprintf(stderr, "usv-fw: CAN interface %s is back\n", iface.c_str());
    reported_down = down;
    app->step(static_cast<std::uint32_t>(timer.stats().overruns), down);
  }
  app->send_zero_commands();
  if (!quiet) print_exit_report(*app, timer, bus);
  return 0;
}
