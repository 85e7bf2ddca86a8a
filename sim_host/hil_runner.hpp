#pragma once
/// Hardware-in-the-loop (docs/hil.md): the plants integrated in real time on CLOCK_MONOTONIC,
/// each vessel's sensor frames and GNSS time published on its own SocketCAN interface (or all on
/// one), the force commands of every vessel's usv-fw read from it. The result is a RunResult like
/// an offline run's.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hal/can_bus.hpp"
#include "hal/clock.hpp"
#include "lockstep_method.hpp"
#include "sensing.hpp"
#include "simulation.hpp"

namespace usv::hal {
class SocketCanBus;
}  // namespace usv::hal

namespace usv::sim {

/// How long before a vessel's expected wake-up its sensors go out (docs/hil.md, "Publication
/// phase"); the firmware's clock runs this far behind the plants' (simulation time 0 is this long
/// before the leader's first cycle).
inline constexpr double kHilPublishLeadS = 0.01;

struct HilOptions {
  std::string interface_name;       ///< as given: one interface, or one per vessel, comma-separated
  double command_timeout_s = 0.5;   ///< a vessel's command older than this is replaced by zero
  double wait_leader_s = 60.0;      ///< how long to wait for the leader's first status frame
  double publish_lead_s = kHilPublishLeadS;  ///< sensors go out this long before a vessel's expected wake-up
  /// --sensors: each vessel's simulated sensor samples at the substep they are received, instead
  /// of the exact state at 10 Hz.
  std::optional<SensingOptions> sensing;
  bool quiet = false;
};

/// One field of one published sensor message, as sent (the truth for the independent decoder).
struct HilTruthRow {
  double t_s = 0.0;        ///< simulation time of the state the message carries
  double wall_s = 0.0;     ///< CLOCK_REALTIME just before the message's first frame was written
  std::uint8_t source = 0;
  std::uint32_t pgn = 0;
  int sid = -1;            ///< -1: the message has no SID
  const char* field = "";
  double value = 0.0;
};

struct HilVesselCounters {
  long commands_accepted = 0;
  long commands_rejected = 0;      ///< wrong length, bad header, field not available or not finite
  long status_frames = 0;
  long status_rejected = 0;
  long failsafe_entries = 0;
  long failsafe_status_frames = 0;
  std::array<long, can::kFailsafeReasonCount> reason_frames{};
  long timeout_instants = 0;       ///< control instants at which the command had timed out (zero applied)
  long timeout_entries = 0;
  long sensor_messages = 0;        ///< exact-state publications, or with --sensors the samples
};

struct HilCounters {
  long frames_sent = 0, send_busy = 0, send_errors = 0, send_down = 0;
  long frames_received = 0, frames_rejected = 0, frames_ignored = 0;
  long sensor_encode_failures = 0;
  long bus_down_ticks = 0, reopens = 0;
  long ticks = 0, overruns = 0, missed_ticks = 0;
  double max_latency_s = 0.0, mean_latency_s = 0.0;
  double leader_wait_s = 0.0;      ///< from start-up to the leader's first status frame
  double wall_duration_s = 0.0;
  int vessel_count = 0;
  std::array<HilVesselCounters, kMaxVessels> vessels;
};

/// Opens the interface for the HIL loop (receiving the force commands and status frames); false
/// with a one-line error when it is missing or down. Before anything is written to disk.
bool open_hil_bus(const std::string& interface_name, hal::SocketCanBus& bus, std::string& error);

/// The interfaces of `--can IFACE[,IFACE...]`: one for every vessel, or one per vessel in order.
/// False with a one-line error on an empty name or a count that is neither.
bool split_hil_interfaces(const std::string& spec, int vessels, std::vector<std::string>& names, std::string& error);

/// The bus HIL runs on: non-blocking frames, and the interface's state (SocketCAN has one; the
/// in-memory bus of the native test is always up).
class HilBus {
 public:
  virtual ~HilBus() = default;
  virtual hal::CanBus& frames() = 0;
  virtual bool is_open() const = 0;
  /// Tries to open the interface again after it went down; true when it is open.
  virtual bool try_reopen() = 0;

 protected:
  HilBus() = default;
  HilBus(const HilBus&) = default;
  HilBus& operator=(const HilBus&) = default;
};

/// Vessel i's bus: buses[i] (the same bus may serve several vessels).
using HilBuses = std::array<HilBus*, kMaxVessels>;

/// Runs the HIL loop on any buses and clock: the plants in real time on `clock` (its
/// sleep_until_ns paces the loop), the vessel controllers wherever they are (other processes
/// over SocketCAN; in the native test, on in-memory buses, run by the clock). Each vessel's GNSS
/// receiver says the time on its bus (126992, 1 Hz): plant::kGnssEpochNs + the clock's time.
/// False with a one-line error (a bus missing, no leader, interrupted).
bool run_hil(const Scenario& scenario, const HilOptions& options, const HilBuses& buses, hal::Clock& clock,
             RunResult& result, HilCounters& counters, std::vector<HilTruthRow>& truth,
             std::vector<StatusRecord>& status, std::string& error);

/// usv-sim hil: run_hil on the buses open_hil_bus opened (vessel i on sockets[i], or all on
/// sockets[0] when there is one), on CLOCK_MONOTONIC; SIGINT and SIGTERM stop the run. False
/// with a one-line error (no leader, interrupted).
bool run_hil_on_socketcan(const Scenario& scenario, const HilOptions& options,
                          const std::vector<hal::SocketCanBus*>& sockets, RunResult& result, HilCounters& counters,
                          std::vector<HilTruthRow>& truth, std::vector<StatusRecord>& status, std::string& error);

/// Vessel `vessel`'s usv-fw configuration for a HIL run: firmware_config_text, and with sensing
/// `estimator = on` with the profile's declarations, each latency less publish_lead_s (at least 0):
/// frames reach the bus at the substep they are received, but the firmware's clock runs
/// publish_lead_s behind the plants', so stamped with the profile's latency a sample would seem
/// measured publish_lead_s early.
std::string hil_firmware_config_text(const Scenario& scenario, int vessel, const std::optional<SensingOptions>& sensing,
                                     double publish_lead_s = kHilPublishLeadS);

/// The counters as the ", \"hil\": {...}" tail of metrics.json.
std::string hil_metrics_json(const HilOptions& options, const HilCounters& counters);
std::string hil_truth_csv(const std::vector<HilTruthRow>& truth);

/// usv-sim hil (registered in cli.cpp).
int command_hil(int argc, char** argv);

}  // namespace usv::sim
