#include "hil_runner.hpp"

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <limits>
#include <optional>

#include "can/codec.hpp"
#include "can/geodetic.hpp"
#include "can/pgn.hpp"
#include "common/angles.hpp"
#include "disturbance.hpp"
#include "firmware_configs.hpp"
#include "hal/loop_timer.hpp"
#include "simulation.hpp"
#include "hal/monotonic_clock.hpp"
#include "hal/socketcan_bus.hpp"
#include "key_value_file.hpp"
#include "model/vessel_model.hpp"
#include "plant_bus.hpp"
#include "sample_publisher.hpp"
#include "separate_buses.hpp"

namespace usv::sim {

namespace {

volatile std::sig_atomic_t g_hil_stop = 0;
void on_hil_signal(int) { g_hil_stop = 1; }

/// Frames drained per plant tick at most (the bus carries about 60 frames per 0.1 s).
constexpr int kMaxFramesPerTick = 256;
/// While the interface is down, reopen attempts every this many ticks.
constexpr long kReopenEveryTicks = 10;

double realtime_s() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// A sample's PGN and the names of its values a and b (nullptr: none), for the truth file.
struct SampleFields {
  std::uint32_t pgn;
  const char* a;
  const char* b;
};
SampleFields sample_fields(plant::SensorMessage m) {
  switch (m) {
    case plant::SensorMessage::kPositionRapid: return {can::kPgnPositionRapid, "x_m", "y_m"};
    case plant::SensorMessage::kGnssPosition: return {can::kPgnGnssPositionData, "x_m", "y_m"};
    case plant::SensorMessage::kCogSog: return {can::kPgnCogSogRapid, "cog_rad", "sog_mps"};
    case plant::SensorMessage::kHeading: return {can::kPgnVesselHeading, "heading_rad", nullptr};
    case plant::SensorMessage::kAttitude: return {can::kPgnAttitude, "yaw_rad", "roll_rad"};
    case plant::SensorMessage::kRateOfTurn: return {can::kPgnRateOfTurn, "rate_radps", nullptr};
    case plant::SensorMessage::kRollRate: return {can::kPgnRollRate, "roll_rate_radps", nullptr};
    case plant::SensorMessage::kWaterSpeed: return {can::kPgnSpeedWater, "water_mps", nullptr};
    case plant::SensorMessage::kSpeedLog: return {can::kPgnSpeedComponents, "water_longitudinal_mps", "water_transverse_mps"};
  }
  return {0, "a", "b"};
}

struct LatestCommand {
  Input tau = Input::Zero();
  std::int64_t rx_ns = 0;
  bool have = false;
};

/// The loop's state, shared by the waiting phase and the real-time phase.
class HilLoop {
 public:
  /// Every buses[i] of the scenario's vessels is non-null (run_hil checks).
  HilLoop(const Scenario& scenario, const HilOptions& options, const HilBuses& buses, hal::Clock& clock,
          HilCounters& counters, std::vector<HilTruthRow>& truth, std::vector<StatusRecord>& status)
      : scenario_(scenario), clock_(clock), c_(counters), truth_(truth), status_(status) {
    n_ = scenario.vessel_count();
    // One plant adapter per distinct bus, serving the vessels on it.
    for (int i = 0; i < n_; ++i) {
      int b = 0;
      while (b < bus_count_ && buses_[static_cast<std::size_t>(b)] != buses[static_cast<std::size_t>(i)]) ++b;
      if (b == bus_count_) {
        buses_[static_cast<std::size_t>(b)] = buses[static_cast<std::size_t>(i)];
        plants_[static_cast<std::size_t>(b)].emplace(buses[static_cast<std::size_t>(i)]->frames(), kOriginLatitudeDeg,
                                                     kOriginLongitudeDeg);
        ++bus_count_;
      }
      plant_of_[static_cast<std::size_t>(i)] = b;
      plants_[static_cast<std::size_t>(b)]->add_vessel(i, sensor_address(i), controller_address(i));
    }
    const double h = scenario.period_s;
    substeps_ = static_cast<int>(std::ceil(h / scenario.max_substep_s - 1e-9));
    dt_s_ = h / substeps_;
    dt_ns_ = static_cast<std::int64_t>(std::llround(dt_s_ * 1e9));
    h_ns_ = dt_ns_ * substeps_;
    lead_ns_ = static_cast<std::int64_t>(std::llround(options.publish_lead_s * 1e9));
    timeout_ns_ = static_cast<std::int64_t>(std::llround(options.command_timeout_s * 1e9));
    states_ = scenario.initial_states;
    if (options.sensing) samples_.reset(*options.sensing, scenario);
    next_pub_tick_.fill(0);
    last_pub_tick_.fill(std::numeric_limits<long>::min() / 2);
    timed_out_.fill(false);
  }

  int substeps() const { return substeps_; }
  std::int64_t dt_ns() const { return dt_ns_; }
  std::int64_t h_ns() const { return h_ns_; }
  std::int64_t lead_ns() const { return lead_ns_; }
  std::int64_t leader_wake_ns() const { return leader_wake_ns_; }

  /// Publishes vessel i's sensors for the current state (simulation time t_s); the truth file
  /// gets what the adapter gave the codec.
  void publish(int i, double t_s) {
    const double wall = realtime_s();
    const plant::PublishedSensors p = plant(i).publish(i, states_[static_cast<std::size_t>(i)]);
    ++c_.vessels[static_cast<std::size_t>(i)].sensor_messages;
    if (p.encode_failures != 0) return;
    const std::uint8_t source = sensor_address(i);
    const auto row = [&](std::uint32_t pgn, int sid, const char* field, double value) {
      truth_.push_back(HilTruthRow{t_s, wall, source, pgn, sid, field, value});
    };
    const fw::SensorValues& v = p.values;
    row(can::kPgnPositionRapid, -1, "latitude_deg", v.latitude_deg);
    row(can::kPgnPositionRapid, -1, "longitude_deg", v.longitude_deg);
    row(can::kPgnAttitude, p.sid, "yaw_rad", v.yaw_rad);
    row(can::kPgnAttitude, p.sid, "roll_rad", v.roll_rad);
    row(can::kPgnRateOfTurn, p.sid, "rate_radps", v.rate_of_turn_radps);
    row(can::kPgnRollRate, p.sid, "roll_rate_radps", v.roll_rate_radps);
    row(can::kPgnSpeedComponents, p.fast_sequence, "water_longitudinal_mps", v.surge_mps);
    row(can::kPgnSpeedComponents, p.fast_sequence, "water_transverse_mps", v.sway_mps);
    row(can::kPgnSpeedComponents, p.fast_sequence, "ground_longitudinal_mps", v.surge_mps);
    row(can::kPgnSpeedComponents, p.fast_sequence, "ground_transverse_mps", v.sway_mps);
  }

  bool sensing() const { return samples_.active(); }

  /// With --sensors: the truth at tick (after the first) and every sample received by then on its
  /// vessel's bus, each field into the truth file.
  void publish_samples(long tick) {
    const double t_s = static_cast<double>(tick) * dt_s_;
    if (tick > 0) samples_.observe(t_s, states_);
    const double wall = realtime_s();
    samples_.publish_received(
        t_s, [this](int i) -> plant::PlantBus& { return plant(i); },
        [](int, const plant::SensorSample&) { return false; },
        [&](int i, const plant::SensorSample& sample, int /*frames*/) {
          ++c_.vessels[static_cast<std::size_t>(i)].sensor_messages;
          const SampleFields f = sample_fields(sample.message);
          truth_.push_back(HilTruthRow{t_s, wall, sensor_address(i), f.pgn, -1, f.a, sample.a});
          if (f.b != nullptr) truth_.push_back(HilTruthRow{t_s, wall, sensor_address(i), f.pgn, -1, f.b, sample.b});
        });
  }

  /// With --sensors: ", \"sensors\": ..., \"sensor_seed\": ..., \"sensing\": {...}" for metrics.json.
  std::string sensing_json(const HilOptions& options) const {
    if (!options.sensing || !samples_.active()) return "";
    std::array<std::string, kMaxVessels> names;
    for (int i = 0; i < n_; ++i) names[static_cast<std::size_t>(i)] = kVesselNames[static_cast<std::size_t>(i)];
    return ", \"sensors\": \"" + options.sensing->name + "\", \"sensor_seed\": " +
           std::to_string(options.sensing->seed) + ", \"sensing\": {" + samples_.counters_json(names) + "}";
  }

  /// Each vessel's GNSS time on its bus, once a second of the clock (the first call included).
  void publish_time_if_due() {
    const std::int64_t now = clock_.now_ns();
    if (time_published_ && now < next_time_ns_) return;
    time_published_ = true;
    next_time_ns_ = now + 1'000'000'000;
    for (int i = 0; i < n_; ++i) plant(i).publish_time(i, plant::kGnssEpochNs + now);
  }

  /// Drains every bus's receive queue (bounded); t_s < 0 while waiting for the leader. A bus that
  /// is down counts once per tick, however many buses are down.
  void drain(double t_s) {
    bool down = false;
    for (int b = 0; b < bus_count_; ++b) {
      HilBus& bus = *buses_[static_cast<std::size_t>(b)];
      if (!bus.is_open()) {
        down = true;
        if (down_ticks_ % kReopenEveryTicks != 0 || !bus.try_reopen()) continue;
        ++c_.reopens;
      }
      plant::ReceivedFromVessel rx;
      for (int n = 0; n < kMaxFramesPerTick && plants_[static_cast<std::size_t>(b)]->receive(rx); ++n) handle(rx, t_s);
    }
    if (down) {
      ++c_.bus_down_ticks;
      ++down_ticks_;
    } else {
      down_ticks_ = 0;
    }
  }

  /// The adapters' frame counts, into the run's counters.
  void collect_counters() const {
    c_.frames_sent = c_.send_busy = c_.send_down = c_.send_errors = 0;
    c_.frames_received = c_.frames_ignored = c_.frames_rejected = c_.sensor_encode_failures = 0;
    for (int b = 0; b < bus_count_; ++b) {
      const plant::PlantBusCounters& p = plants_[static_cast<std::size_t>(b)]->counters();
      c_.frames_sent += p.frames_sent;
      c_.send_busy += p.send_busy;
      c_.send_down += p.send_down;
      c_.send_errors += p.send_errors;
      c_.frames_received += p.frames_received;
      c_.frames_ignored += p.frames_ignored;
      c_.frames_rejected += p.commands_rejected + p.status_rejected;
      c_.sensor_encode_failures += p.sensor_encode_failures;
    }
  }

  /// The force command each vessel's plant applies now (zero after the timeout).
  void update_applied(bool control_instant) {
    const std::int64_t now = clock_.now_ns();
    for (int i = 0; i < n_; ++i) {
      const LatestCommand& cmd = latest_[static_cast<std::size_t>(i)];
      const bool fresh = cmd.have && now - cmd.rx_ns <= timeout_ns_;
      applied_[static_cast<std::size_t>(i)] = fresh ? cmd.tau : Input::Zero();
      HilVesselCounters& vc = c_.vessels[static_cast<std::size_t>(i)];
      if (control_instant) {
        if (!fresh) ++vc.timeout_instants;
        if (!fresh && !timed_out_[static_cast<std::size_t>(i)]) ++vc.timeout_entries;
        timed_out_[static_cast<std::size_t>(i)] = !fresh;
      }
    }
  }

  bool leader_seen() const { return leader_seen_; }

  /// Aligns every vessel's publication with its own loop once the epoch is known.
  void set_epoch(std::int64_t epoch_ns) {
    epoch_ns_ = epoch_ns;
    epoch_set_ = true;
  }

  void publish_due(long tick) {
    const double t_s = static_cast<double>(tick) * dt_s_;
    for (int i = 0; i < n_; ++i) {
      if (tick < next_pub_tick_[static_cast<std::size_t>(i)]) continue;
      publish(i, t_s);
      last_pub_tick_[static_cast<std::size_t>(i)] = tick;
      next_pub_tick_[static_cast<std::size_t>(i)] = tick + substeps_;
    }
  }

  void integrate(long tick, const DisturbanceSource& disturbance) {
    const double t = static_cast<double>(tick) * dt_s_;
    for (int i = 0; i < n_; ++i) {
      states_[static_cast<std::size_t>(i)] = rk4_step(scenario_.vessels[static_cast<std::size_t>(i)], states_[static_cast<std::size_t>(i)],
                                                      applied_[static_cast<std::size_t>(i)], disturbance, t, dt_s_);
    }
  }

  void set_tick(long tick) { tick_ = tick; }
  const std::array<State, kMaxVessels>& states() const { return states_; }
  const std::array<Input, kMaxVessels>& applied() const { return applied_; }

 private:
  SamplePublisher samples_;

  plant::PlantBus& plant(int vessel) {
    return *plants_[static_cast<std::size_t>(plant_of_[static_cast<std::size_t>(vessel)])];
  }

  void handle(const plant::ReceivedFromVessel& rx, double t_s) {
    if (rx.vessel < 0 || rx.vessel >= n_) return;
    HilVesselCounters& vc = c_.vessels[static_cast<std::size_t>(rx.vessel)];
    switch (rx.kind) {
      case plant::FrameKind::kCommandRejected: ++vc.commands_rejected; return;
      case plant::FrameKind::kStatusRejected: ++vc.status_rejected; return;
      case plant::FrameKind::kCommand: {
        ++vc.commands_accepted;
        LatestCommand& latest = latest_[static_cast<std::size_t>(rx.vessel)];
        latest.tau = rx.tau;
        latest.rx_ns = rx.receive_time_ns;
        latest.have = true;
        return;
      }
      case plant::FrameKind::kStatus: on_status(rx, t_s, vc); return;
      default: return;
    }
  }

  void on_status(const plant::ReceivedFromVessel& rx, double t_s, HilVesselCounters& vc) {
    const int vessel = rx.vessel;
    StatusRecord rec;
    rec.t_s = t_s;
    rec.vessel = vessel;
    rec.status = rx.status;
    if (status_.size() < status_.capacity()) status_.push_back(rec);
    ++vc.status_frames;
    if (rec.status.mode == can::ControllerMode::kFailsafe) {
      ++vc.failsafe_status_frames;
      if (last_mode_[static_cast<std::size_t>(vessel)] != can::ControllerMode::kFailsafe) ++vc.failsafe_entries;
    }
    last_mode_[static_cast<std::size_t>(vessel)] = rec.status.mode;
    const auto reason = static_cast<std::size_t>(rec.status.reason);
    if (reason < vc.reason_frames.size()) ++vc.reason_frames[reason];
    // The cycle started step_time before the status frame: that is the vessel's wake-up.
    const std::int64_t step_ns = static_cast<std::int64_t>(std::llround(rec.status.step_time_s.value_or(0.0) * 1e9));
    const std::int64_t wake_ns = rx.receive_time_ns - step_ns;
    if (vessel == 0 && !leader_seen_) {
      leader_seen_ = true;
      leader_wake_ns_ = wake_ns;
    }
    if (epoch_set_) {
      // Next publication: lead_ns before the vessel's next wake-up, at the tick at or before it,
      // never twice within half a period.
      const std::int64_t target = wake_ns + h_ns_ - lead_ns_ - epoch_ns_;
      long tick = target >= 0 ? static_cast<long>(target / dt_ns_) : 0;
      const long earliest = last_pub_tick_[static_cast<std::size_t>(vessel)] + substeps_ / 2;
      if (tick < earliest) tick = earliest;
      if (tick < tick_ + 1) tick = tick_ + 1;
      next_pub_tick_[static_cast<std::size_t>(vessel)] = tick;
    }
  }

  const Scenario& scenario_;
  std::array<HilBus*, kMaxVessels> buses_{};              ///< the distinct buses, bus_count_ of them
  std::array<std::optional<plant::PlantBus>, kMaxVessels> plants_;  ///< one adapter per distinct bus
  std::array<int, kMaxVessels> plant_of_{};               ///< vessel -> its bus's adapter
  int bus_count_ = 0;
  bool time_published_ = false;
  std::int64_t next_time_ns_ = 0;
  hal::Clock& clock_;
  HilCounters& c_;
  std::vector<HilTruthRow>& truth_;
  std::vector<StatusRecord>& status_;
  int substeps_ = 1;
  double dt_s_ = 0.01;
  std::int64_t dt_ns_ = 0, h_ns_ = 0, lead_ns_ = 0, timeout_ns_ = 0;
  std::int64_t leader_wake_ns_ = 0, epoch_ns_ = 0;
  bool leader_seen_ = false, epoch_set_ = false;
  long tick_ = 0;
  long down_ticks_ = 0;
  int n_ = 0;  ///< vessels
  std::array<State, kMaxVessels> states_;
  std::array<Input, kMaxVessels> applied_{};
  std::array<LatestCommand, kMaxVessels> latest_{};
  std::array<long, kMaxVessels> next_pub_tick_{};
  std::array<long, kMaxVessels> last_pub_tick_{};
  std::array<bool, kMaxVessels> timed_out_{};
  std::array<can::ControllerMode, kMaxVessels> last_mode_{};
};

/// SocketCAN as HIL's bus.
class SocketCanHilBus final : public HilBus {
 public:
  explicit SocketCanHilBus(hal::SocketCanBus& bus) : bus_(bus) {}
  hal::CanBus& frames() override { return bus_; }
  bool is_open() const override { return bus_.is_open(); }
  bool try_reopen() override { return bus_.try_reopen(); }

 private:
  hal::SocketCanBus& bus_;
};

}  // namespace

bool open_hil_bus(const std::string& interface_name, hal::SocketCanBus& bus, std::string& error) {
  hal::SocketCanOptions can_options;
  can_options.pgns[0] = can::kPgnForceCommand;
  can_options.pgns[1] = can::kPgnControllerStatus;
  can_options.pgn_count = 2;
  return bus.open(interface_name, can_options, error);
}

bool split_hil_interfaces(const std::string& spec, int vessels, std::vector<std::string>& names, std::string& error) {
  names.clear();
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = spec.find(',', start);
    const std::string name = spec.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (name.empty()) {
      error = "--can " + spec + ": an empty interface name";
      return false;
    }
    names.push_back(name);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (names.size() != 1 && names.size() != static_cast<std::size_t>(vessels)) {
    error = "--can " + spec + ": " + std::to_string(names.size()) + " interfaces for " + std::to_string(vessels) +
            " vessels (give one for all, or one per vessel)";
    return false;
  }
  return true;
}

bool run_hil_on_socketcan(const Scenario& scenario, const HilOptions& options,
                          const std::vector<hal::SocketCanBus*>& sockets, RunResult& result, HilCounters& c,
                          std::vector<HilTruthRow>& truth, std::vector<StatusRecord>& status, std::string& error) {
  std::vector<SocketCanHilBus> wrapped;
  wrapped.reserve(sockets.size());
  for (hal::SocketCanBus* s : sockets) wrapped.emplace_back(*s);
  HilBuses buses{};
  for (int i = 0; i < scenario.vessel_count() && !wrapped.empty(); ++i) {
    buses[static_cast<std::size_t>(i)] = &wrapped[wrapped.size() == 1 ? 0 : static_cast<std::size_t>(i)];
  }
  hal::MonotonicClock clock;
  g_hil_stop = 0;
  std::signal(SIGINT, on_hil_signal);
  std::signal(SIGTERM, on_hil_signal);
  return run_hil(scenario, options, buses, clock, result, c, truth, status, error);
}

bool run_hil(const Scenario& scenario, const HilOptions& options, const HilBuses& buses, hal::Clock& clock,
             RunResult& result, HilCounters& c, std::vector<HilTruthRow>& truth, std::vector<StatusRecord>& status,
             std::string& error) {
  for (int i = 0; i < scenario.vessel_count(); ++i) {
    if (buses[static_cast<std::size_t>(i)] == nullptr) {
      error = std::string("no bus for ") + kVesselNames[static_cast<std::size_t>(i)];
      return false;
    }
  }
  const long steps = std::lround(scenario.duration_s / scenario.period_s);
  truth.clear();
  status.clear();
  // Reserved up front (sensor messages at 10 Hz, ten truth rows each; status frames at 10 Hz):
  // with the waiting phase and some slack.
  const std::size_t publications = static_cast<std::size_t>(steps + 1 + 10 * options.wait_leader_s) * static_cast<std::size_t>(scenario.vessel_count()) * 2;
  // With --sensors: every stream's samples, two fields each (about 110 samples/s per rtk vessel).
  const std::size_t sample_rows = options.sensing ? static_cast<std::size_t>(scenario.duration_s + 1.0) * 500 *
                                                        static_cast<std::size_t>(scenario.vessel_count())
                                                  : 0;
  truth.reserve(publications * 10 + sample_rows);
  status.reserve(publications);
  c.vessel_count = scenario.vessel_count();
  HilLoop loop(scenario, options, buses, clock, c, truth, status);
  RunRecorder recorder(scenario, "hil", false, loop.substeps());

  // Waiting phase: the plants rest at their initial states, published every period, until the
  // leader's first status frame tells when its loop (and mission clock) started.
  const std::int64_t start_ns = clock.now_ns();
  const std::int64_t wait_ns = static_cast<std::int64_t>(options.wait_leader_s * 1e9);
  std::int64_t next_pub_ns = start_ns;
  while (!loop.leader_seen()) {
    if (g_hil_stop != 0) {
      error = "interrupted while waiting for the leader";
      return false;
    }
    const std::int64_t now = clock.now_ns();
    if (now - start_ns > wait_ns) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "no status frame from the leader's controller (address 0x%02X) within %.0f s",
                    controller_address(0), options.wait_leader_s);
      error = buf;
      return false;
    }
    loop.publish_time_if_due();
    // With --sensors nothing is measured before time 0 (as offline): the controllers start on the
    // first samples.
    if (!loop.sensing() && now >= next_pub_ns) {
      for (int i = 0; i < scenario.vessel_count(); ++i) loop.publish(i, 0.0);
      next_pub_ns += loop.h_ns();
    }
    loop.drain(-1.0);
    clock.sleep_until_ns(now + 1000000);
  }
  // Simulation time 0 is lead_ns before the leader's first wake-up: its mission clock and the
  // plants' clock then agree, and its sensors arrive just before each of its cycles.
  const std::int64_t epoch_ns = loop.leader_wake_ns() - loop.lead_ns();
  c.leader_wait_s = 1e-9 * static_cast<double>(epoch_ns - start_ns);
  loop.set_epoch(epoch_ns);

  const DisturbanceSource disturbance = disturbance_source(scenario.disturbance);
  hal::LoopTimer timer(clock, loop.dt_ns());
  timer.start_at(epoch_ns);
  const long total_ticks = steps * loop.substeps();
  const std::array<Disturbance, kMaxVessels> no_estimate = filled<Disturbance, kMaxVessels>(Disturbance::Zero());
  hal::LoopWake wake;
  long tick = 0;
  bool done = false;
  while (!done && g_hil_stop == 0 && timer.wait_next(wake)) {
    // Late wake-ups run the ticks they missed back to back, so simulation time keeps up with the clock.
    for (std::int64_t r = 0; r <= wake.missed && !done; ++r, ++tick) {
      loop.set_tick(tick);
      const double t = static_cast<double>(tick) * (1e-9 * static_cast<double>(loop.dt_ns()));
      loop.drain(t);
      const bool control_instant = tick % loop.substeps() == 0;
      loop.update_applied(control_instant);
      if (control_instant) {
        // The firmware does not put its desired state on the bus: the state itself stands in.
        if (recorder.record(t, loop.states(), loop.states(), loop.applied(), no_estimate, disturbance.at(t)) ||
            tick >= total_ticks) {
          done = true;
          break;
        }
      }
      loop.publish_time_if_due();
      if (loop.sensing()) {
        loop.publish_samples(tick);
      } else {
        loop.publish_due(tick);
      }
      loop.integrate(tick, disturbance);
      for (const State& st : loop.states()) {
        if (!st.allFinite() && !done) {
          recorder.diverged_at(t);
          done = true;
        }
      }
    }
  }
  loop.collect_counters();
  const hal::LoopTimerStats& ts = timer.stats();
  c.ticks = tick;
  c.overruns = static_cast<long>(ts.overruns);
  c.missed_ticks = static_cast<long>(ts.missed_deadlines);
  c.max_latency_s = 1e-9 * static_cast<double>(ts.max_latency_ns);
  c.mean_latency_s = ts.cycles > 0 ? 1e-9 * static_cast<double>(ts.total_latency_ns) / static_cast<double>(ts.cycles) : 0.0;
  c.wall_duration_s = 1e-9 * static_cast<double>(clock.now_ns() - epoch_ns);
  result = recorder.finish(hil_metrics_json(options, c) + loop.sensing_json(options), {});
  return true;
}

std::string hil_firmware_config_text(const Scenario& scenario, int vessel, const std::optional<SensingOptions>& sensing,
                                     double publish_lead_s) {
  std::string text = firmware_config_text(scenario, vessel);
  if (!sensing) return text;
  fw::SensorDeclarations d = declarations_for(sensing->profile);
  for (double* latency_s : {&d.gnss_latency_s, &d.heading_latency_s, &d.attitude_latency_s, &d.rate_of_turn_latency_s,
                            &d.roll_rate_latency_s, &d.water_speed_latency_s, &d.log_latency_s}) {
    *latency_s = std::max(0.0, *latency_s - publish_lead_s);
  }
  return text + "\n# usv-sim hil --sensors " + sensing->name + ": the onboard estimator; latencies less the HIL's " +
         "publication lead (" + cfg::exact_text(publish_lead_s) + " s, docs/hil.md)\n" + fw::estimator_config_text(d);
}

std::string hil_metrics_json(const HilOptions& options, const HilCounters& c) {
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                ", \"hil\": {\"interface\": \"%s\", \"command_timeout_s\": %.6g, \"publish_lead_s\": %.6g, "
                "\"frames_sent\": %ld, \"send_busy\": %ld, \"send_errors\": %ld, \"send_down\": %ld, "
                "\"frames_received\": %ld, \"frames_rejected\": %ld, \"frames_ignored\": %ld, "
                "\"sensor_encode_failures\": %ld, \"bus_down_ticks\": %ld, \"reopens\": %ld, \"ticks\": %ld, "
                "\"overruns\": %ld, \"missed_ticks\": %ld, \"max_latency_s\": %.6f, \"mean_latency_s\": %.6f, "
                "\"leader_wait_s\": %.3f, \"wall_duration_s\": %.3f, \"vessels\": {",
                options.interface_name.c_str(), options.command_timeout_s, options.publish_lead_s, c.frames_sent,
                c.send_busy, c.send_errors, c.send_down, c.frames_received, c.frames_rejected, c.frames_ignored,
                c.sensor_encode_failures, c.bus_down_ticks, c.reopens, c.ticks, c.overruns, c.missed_ticks,
                c.max_latency_s, c.mean_latency_s, c.leader_wait_s, c.wall_duration_s);
  std::string out = buf;
  for (int i = 0; i < c.vessel_count; ++i) {
    const HilVesselCounters& v = c.vessels[static_cast<std::size_t>(i)];
    std::string reasons = "{";
    for (std::size_t r = 1; r < v.reason_frames.size(); ++r) {
      if (v.reason_frames[r] == 0) continue;
      std::snprintf(buf, sizeof buf, "%s\"%s\": %ld", reasons.size() > 1 ? ", " : "",
                    can::to_string(static_cast<can::FailsafeReason>(r)), v.reason_frames[r]);
      reasons += buf;
    }
    reasons += "}";
    std::snprintf(buf, sizeof buf,
                  "%s\"%s\": {\"commands_accepted\": %ld, \"commands_rejected\": %ld, \"status_frames\": %ld, "
                  "\"status_rejected\": %ld, \"failsafe_entries\": %ld, \"failsafe_status_frames\": %ld, "
                  "\"failsafe_reason_frames\": %s, \"timeout_instants\": %ld, \"timeout_entries\": %ld, "
                  "\"sensor_publications\": %ld}",
                  i == 0 ? "" : ", ", kVesselNames[static_cast<std::size_t>(i)], v.commands_accepted,
                  v.commands_rejected, v.status_frames, v.status_rejected, v.failsafe_entries,
                  v.failsafe_status_frames, reasons.c_str(), v.timeout_instants, v.timeout_entries,
                  v.sensor_messages);
    out += buf;
  }
  return out + "}}";
}

std::string hil_truth_csv(const std::vector<HilTruthRow>& truth) {
  std::string csv = "t_s,wall_s,source,pgn,sid,field,value\n";
  csv.reserve(truth.size() * 64 + 64);
  char buf[192];
  for (const HilTruthRow& r : truth) {
    std::snprintf(buf, sizeof buf, "%.3f,%.6f,%u,%u,%d,%s,%.10g\n", r.t_s, r.wall_s, r.source, r.pgn, r.sid, r.field,
                  r.value);
    csv += buf;
  }
  return csv;
}

}  // namespace usv::sim
