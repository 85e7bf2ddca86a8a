#pragma once
/// One cycle of the vessel's fixed-rate loop, everything after the sleep (architecture.md, "The
/// loop"): drain and decode the vessel's own bus, the fleet link, assemble the state, failsafe,
/// observer, desired trajectory, one MPC step (or the degraded hold), commands, the leader's
/// trajectory and every vessel's beacon on the link, status. No heap, no exceptions, bounded.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>

#include "allocation.hpp"
#include "can/codec.hpp"
#include "can/pgn.hpp"
#include "can/reassembler.hpp"
#include "controller/vessel_controller.hpp"
#include "failsafe_monitor.hpp"
#include "firmware_config.hpp"
#include "fleet_link_client.hpp"
#include "neighbour_set.hpp"
#include "gnss_clock.hpp"
#include "hal/can_bus.hpp"
#include "hal/clock.hpp"
#include "sensor_inputs.hpp"
#include "sensor_measurements.hpp"

namespace usv::fw {

/// What one cycle did (telemetry and the lock-step harness).
struct CycleReport {
  can::ControllerMode mode = can::ControllerMode::kStartup;
  can::FailsafeReason reason = can::FailsafeReason::kNone;
  bool restarted = false;            ///< the controller was reset this cycle (entering tracking)
  double mission_time_s = 0.0;
  State chi = State::Zero();         ///< assembled state (valid when tracking)
  State desired = State::Zero();
  Input tau = Input::Zero();         ///< commanded this cycle
  Disturbance estimate = Disturbance::Zero();
  mpc::MpcStepReport mpc;
  bool solved = false;               ///< an MPC step ran this cycle
  bool degraded = false;             ///< a follower holding its course: the leader's trajectory is too old
  ctl::LeaderLinkState leader_link = ctl::LeaderLinkState::kLost;  ///< followers: the trajectory's state
};

/// Counters since start-up.
struct LoopCounters {
  std::uint32_t cycles = 0;
  std::uint32_t frames_received = 0;
  std::uint32_t frames_ignored = 0;      ///< from sources this vessel does not listen to
  std::uint32_t decode_errors = 0;
  std::uint32_t drain_limit_hits = 0;    ///< cycles that stopped draining at the bound
  std::uint32_t send_busy = 0;           ///< frames the bus could not take (retried by the next cycle's frame)
  std::uint32_t send_errors = 0;
  std::uint32_t encode_errors = 0;
  std::uint32_t non_finite_commands = 0; ///< never sent: replaced by zero
  std::uint32_t allocation_saturations = 0;
  std::uint32_t failsafe_entries = 0;
  std::uint32_t leader_discontinuities = 0;  ///< trajectories held back: they did not continue the last one
  std::uint32_t degraded_cycles = 0;         ///< cycles holding course (the leader's trajectory too old)
  std::uint32_t measurements_refused = 0;    ///< estimator: measurements push() refused (too old, full, ...)
};

class VesselLoop {
 public:
  /// `link` and `key` (both or neither) carry the fleet link: without them a leader sends no
  /// trajectory and a follower has none (failsafe, kLeaderStale).
  VesselLoop(const FirmwareConfig& config, hal::CanBus& bus, const hal::Clock& clock, hal::FleetLink* link,
             const link::FleetKey* key)
      : config_(config), bus_(bus), clock_(clock), link_(link), key_(key), sensors_(config),
        monitor_(config.failsafe_hold_s), controller_(vessel_controller_settings(config)),
        decoder_(config.sensors, can::GeoOrigin{config.origin_latitude_deg, config.origin_longitude_deg}) {}

  /// Runs one cycle at the clock's current time; bus_down: the driver reports the interface gone.
  const CycleReport& step(std::uint32_t overrun_count = 0, bool bus_down = false) {
    const std::int64_t start_ns = clock_.now_ns();
    if (!started_) {
      started_ = true;
      epoch_ns_ = start_ns;
      last_cycle_ns_ = start_ns;
      // The estimator's clock: seconds since the first cycle.
      if (config_.estimator) controller_.start_estimator(0.0);
    }
    ++counters_.cycles;
    if (config_.estimator) catch_up_estimator(start_ns);
    drain(start_ns);
    // The link starts with the first GNSS time: datagrams carry it, and the first sequence number
    // is taken from it (link::sequence_start_from_gnss).
    const std::int64_t now_gnss_ns = gnss_.valid() ? gnss_.gnss_ns(start_ns) : 0;
    if (!client_ && link_ != nullptr && key_ != nullptr && gnss_.valid()) {
      client_.emplace(*link_, *key_, fleet_link_settings(config_), link::sequence_start_from_gnss(now_gnss_ns));
    }
    if (client_) client_->receive(now_gnss_ns);

    CycleReport& r = report_;
    r.solved = false;
    r.degraded = false;
    r.mpc = mpc::MpcStepReport{};
    r.leader_link = client_ ? client_->leader_state(now_gnss_ns) : ctl::LeaderLinkState::kLost;
    can::FailsafeReason problem = config_.estimator ? estimate(start_ns, r.chi) : sensors_.assemble(start_ns, r.chi);
    if (bus_down) problem = can::FailsafeReason::kBusDown;
    const fleet::FollowerAction action =
        config_.is_leader() ? fleet::FollowerAction::kTrack : fleet::follower_action(r.leader_link);
    if (problem == can::FailsafeReason::kNone && action == fleet::FollowerAction::kStop) {
      problem = can::FailsafeReason::kLeaderStale;
    }
    r.restarted = monitor_.update(problem, start_ns);
    r.mode = monitor_.mode();
    r.reason = monitor_.reason();
    counters_.failsafe_entries = monitor_.entries();

    Input tau = Input::Zero();
    if (monitor_.tracking()) {
      if (r.restarted) controller_.restart(r.chi);
      const double dt_s = 1e-9 * static_cast<double>(start_ns - last_tracking_ns_);
      last_tracking_ns_ = start_ns;
      r.degraded = action == fleet::FollowerAction::kHoldCourse;
      r.mission_time_s = controller_.is_leader() ? 1e-9 * static_cast<double>(start_ns - epoch_ns_)
                                                 : client_->mission_time_s(now_gnss_ns);
      // The other vessels' beacons for the separation rows (docs/separation.md).
      const mpc::NeighbourSet* neighbours = nullptr;
      if (client_) {
        const fleet::FleetLinkSettings& ls = client_->settings();
        fleet::neighbours_from_beacons(client_->neighbours(), ls.vessel_count, ls.own_id, ls.leader_id, now_gnss_ns,
                                       neighbours_);
        neighbours = &neighbours_;
      }
      const ctl::VesselStep& out =
          r.degraded ? controller_.hold(r.chi, dt_s)
                     : controller_.step(r.mission_time_s, r.chi, dt_s,
                                        controller_.is_leader() ? nullptr : &client_->trajectory(), neighbours);
      counters_.degraded_cycles += r.degraded ? 1 : 0;
      r.estimate = out.estimate;
      r.mpc = out.mpc;
      r.desired = out.desired;
      r.solved = true;
      tau = out.tau;
      counters_.non_finite_commands = controller_.non_finite_commands();
    }
    r.tau = tau;
    send_commands(tau);
    if (client_) {
      if (controller_.is_leader() && r.solved) client_->send_trajectory(controller_.broadcast(), now_gnss_ns);
      if (r.chi.allFinite()) client_->send_beacon(beacon(r), now_gnss_ns);
      counters_.leader_discontinuities = static_cast<std::uint32_t>(client_->counters().leader_discontinuities);
    }
    send_status(overrun_count, clock_.now_ns() - start_ns);
    return r;
  }

  /// Zero thrust and moments (shutdown); tracking always restarts from a zero previous input.
  void send_zero_commands() { send_commands(Input::Zero()); }

  const LoopCounters& counters() const { return counters_; }
  /// With `estimator = on`: the decoder of the sensor frames.
  const SensorFrameDecoder& sensor_decoder() const { return decoder_; }
  /// With `estimator = on`: its health at the last cycle.
  const est::EstimatorHealthReport& estimator_health() const { return estimator_health_; }
  const CycleReport& last() const { return report_; }
  const SensorInputs& sensors() const { return sensors_; }
  const can::FastPacketReassembler& reassembler() const { return reassembler_; }
  const ctl::VesselController& controller() const { return controller_; }
  /// The fleet link's end (empty until the first GNSS time, or without a link).
  const std::optional<fleet::FleetLinkClient>& link() const { return client_; }
  const GnssClock& gnss() const { return gnss_; }

 private:
  /// This vessel's state beacon: where it is, how it moves, where it expects to be.
  link::StateBeacon beacon(const CycleReport& r) const {
    const link::VesselMode mode = r.mode != can::ControllerMode::kTracking ? link::VesselMode::kFailsafe
                                  : r.degraded                              ? link::VesselMode::kDegraded
                                                                            : link::VesselMode::kTracking;
    return fleet::state_beacon(r.chi, mode, r.solved && !r.degraded ? &controller_.predicted_path() : nullptr);
  }

  /// With the estimator: advances it to this cycle and says whether its state may be steered by.
  can::FailsafeReason estimate(std::int64_t now_ns, State& chi) {
    const double dt_s = 1e-9 * static_cast<double>(now_ns - last_cycle_ns_);
    last_cycle_ns_ = now_ns;
    const est::EstimatorHealthReport health = advance_estimator_by(dt_s);
    chi = controller_.estimator()->state();
    estimator_health_ = health;
    return failsafe_reason(health);
  }

  /// The estimator steps of one late cycle at most (25 x 0.2 s: a 5 s stall).
  static constexpr int kMaxCatchUpSteps = 25;

  /// Advances the estimator by dt_s in steps no longer than the filter takes (a late cycle: a
  /// slow step or wake-up): it refuses a longer one, and its clock would then stay behind the
  /// loop's for good, every later measurement (stamped on the loop's clock) from its future. At
  /// most kMaxCatchUpSteps: after a longer stall the state is stale anyway and the health says so.
  est::EstimatorHealthReport advance_estimator_by(double dt_s) {
    const double max_step_s = controller_.estimator()->settings().max_step_s;
    const int steps = dt_s > max_step_s ? std::min(kMaxCatchUpSteps, static_cast<int>(std::ceil(dt_s / max_step_s))) : 1;
    est::EstimatorHealthReport health = controller_.estimator()->health();
    for (int k = 0; k < steps && dt_s > 0.0; ++k) health = controller_.advance_estimator(std::min(dt_s / steps, max_step_s));
    return health;
  }

  /// Before the drain of a late cycle: the frames it brings are stamped up to now, further ahead
  /// of the estimator (still at the last cycle) than it takes (max_future_s). So it is first
  /// advanced to one period before now; what is then older than its fusion window is refused as
  /// too old (stale by then), the freshest period is fused as in any cycle.
  void catch_up_estimator(std::int64_t now_ns) {
    const double gap_s = 1e-9 * static_cast<double>(now_ns - last_cycle_ns_);
    if (gap_s <= controller_.estimator()->settings().max_future_s) return;
    const double catch_up_s = gap_s - config_.control.period_s;
    (void)advance_estimator_by(catch_up_s);
    last_cycle_ns_ += static_cast<std::int64_t>(std::llround(catch_up_s * 1e9));
  }

  static can::FailsafeReason failsafe_reason(const est::EstimatorHealthReport& h) {
    using est::EstimatorHealth;
    using est::MeasurementKind;
    switch (h.status) {
      case EstimatorHealth::kHealthy: return can::FailsafeReason::kNone;
      case EstimatorHealth::kUninitialized: return can::FailsafeReason::kEstimatorUninitialized;
      case EstimatorHealth::kPositionUncertain: return can::FailsafeReason::kPositionUncertain;
      case EstimatorHealth::kSensorStale:
      default: {
        const auto stale = [&h](MeasurementKind k) { return ((h.stale_kinds >> est::kind_index(k)) & 1u) != 0u; };
        if (stale(MeasurementKind::kPositionNorth) || stale(MeasurementKind::kPositionEast)) {
          return can::FailsafeReason::kPositionStale;
        }
        if (stale(MeasurementKind::kRateOfTurn)) return can::FailsafeReason::kRateOfTurnStale;
        if (stale(MeasurementKind::kRollRate)) return can::FailsafeReason::kRollRateStale;
        if (stale(MeasurementKind::kSpeedThroughWater) || stale(MeasurementKind::kLogSurge)) {
          return can::FailsafeReason::kSpeedStale;
        }
        return can::FailsafeReason::kAttitudeStale;
      }
    }
  }

  void drain(std::int64_t now_ns) {
    hal::ReceivedFrame rx;
    int n = 0;
    for (; n < config_.max_frames_per_cycle; ++n) {
      if (bus_.receive(rx) != hal::CanStatus::kOk) break;
      ++counters_.frames_received;
      handle_frame(rx);
    }
    if (n == config_.max_frames_per_cycle) ++counters_.drain_limit_hits;
    (void)now_ns;
  }

  void handle_frame(const hal::ReceivedFrame& rx) {
    const can::Identifier id = can::unpack_identifier(rx.frame.id);
    // The vessel's own bus carries its sensors and actuators only; the leader is on the link.
    const bool from_sensors = id.source == config_.can.sensors;
    if (!from_sensors) {
      ++counters_.frames_ignored;
      return;
    }
    if (config_.estimator && id.pgn != can::kPgnSystemTime) {
      estimator_frame(rx);
      return;
    }
    if (can::is_fast_packet(id.pgn)) {
      can::FastPacketReassembler::Completed done{};
      const can::CodecStatus st = reassembler_.push(rx.frame, rx.receive_time_ns, done);
      if (st == can::CodecStatus::kOk) {
        handle_message(done.pgn, done.payload, done.length, rx.receive_time_ns);
      } else if (st != can::CodecStatus::kIncomplete) {
        ++counters_.decode_errors;
      }
      return;
    }
    handle_message(id.pgn, rx.frame.data.data(), rx.frame.length, rx.receive_time_ns);
  }

  /// A sensor frame for the estimator: its measurements, stamped on the estimator's clock.
  void estimator_frame(const hal::ReceivedFrame& rx) {
    SensorFrameDecoder::Measurements m{};
    int count = 0;
    const double rx_s = 1e-9 * static_cast<double>(rx.receive_time_ns - epoch_ns_);
    const SensorFrameResult r = decoder_.decode(rx.frame, rx.receive_time_ns, rx_s, m, count);
    if (r == SensorFrameResult::kDecodeError) ++counters_.decode_errors;
    if (r == SensorFrameResult::kNotSensor) ++counters_.frames_ignored;
    for (int i = 0; i < count; ++i) {
      if (controller_.push_measurement(m[static_cast<std::size_t>(i)]) != est::PushStatus::kAccepted) {
        ++counters_.measurements_refused;
      }
    }
  }

  template <class Msg>
  bool decoded(const std::uint8_t* payload, std::size_t length, Msg& msg) {
    if (can::decode(payload, length, msg) == can::CodecStatus::kOk) return true;
    ++counters_.decode_errors;
    return false;
  }

  void handle_message(std::uint32_t pgn, const std::uint8_t* payload, std::size_t length, std::int64_t rx_ns) {
    {
      switch (pgn) {
        case can::kPgnPositionRapid: {
          can::PositionRapid m;
          if (decoded(payload, length, m)) sensors_.on_position(m, rx_ns);
          return;
        }
        case can::kPgnAttitude: {
          can::Attitude m;
          if (decoded(payload, length, m)) sensors_.on_attitude(m, rx_ns);
          return;
        }
        case can::kPgnRateOfTurn: {
          can::RateOfTurn m;
          if (decoded(payload, length, m)) sensors_.on_rate_of_turn(m, rx_ns);
          return;
        }
        case can::kPgnSpeedComponents: {
          can::SpeedComponents m;
          if (decoded(payload, length, m)) sensors_.on_speed(m, rx_ns);
          return;
        }
        case can::kPgnRollRate: {
          can::RollRate m;
          if (decoded(payload, length, m)) sensors_.on_roll_rate(m, rx_ns);
          return;
        }
        case can::kPgnSystemTime: {
          can::SystemTime m;
          if (decoded(payload, length, m)) gnss_.on_system_time(m, rx_ns);
          return;
        }
        default:
          ++counters_.frames_ignored;
          return;
      }
    }
  }

  void send(const hal::CanFrame& frame) {
    const hal::CanStatus st = bus_.send(frame);
    if (st == hal::CanStatus::kBusy) ++counters_.send_busy;
    else if (st != hal::CanStatus::kOk) ++counters_.send_errors;
  }

  can::Identifier id_of(std::uint32_t pgn) const {
    can::Identifier id;
    id.priority = can::default_priority(pgn);
    id.pgn = pgn;
    id.source = config_.can.controller;
    return id;
  }

  void send_commands(const Input& tau) {
    can::ForceCommand cmd;
    cmd.sequence = command_sequence_++;
    cmd.tau_u_n = tau[kTauU];
    cmd.tau_p_nm = tau[kTauP];
    cmd.tau_r_nm = tau[kTauR];
    hal::CanFrame frame;
    if (can::encode(cmd, id_of(can::kPgnForceCommand), frame) == can::CodecStatus::kOk) {
      send(frame);
    } else {
      ++counters_.encode_errors;
    }
    if (config_.allocation.kind != AllocationKind::kRudderThruster) return;
    const ActuatorOrders orders = allocate(config_.allocation, tau);
    counters_.allocation_saturations += orders.saturated ? 1 : 0;
    if (can::encode(orders.thruster, id_of(can::kPgnThrusterControl), frame) == can::CodecStatus::kOk) {
      send(frame);
    } else {
      ++counters_.encode_errors;
    }
    if (can::encode(orders.rudder, id_of(can::kPgnRudder), frame) == can::CodecStatus::kOk) {
      send(frame);
    } else {
      ++counters_.encode_errors;
    }
  }

  void send_status(std::uint32_t overruns, std::int64_t step_ns) {
    can::ControllerStatus s;
    s.mode = report_.mode;
    // Tracking with a reason: degraded, holding course because the leader's trajectory is too old.
    s.reason = report_.degraded ? can::FailsafeReason::kLeaderStale : report_.reason;
    s.solver_status = static_cast<std::uint8_t>(report_.mpc.qp_status);
    s.solver_iterations = static_cast<std::uint8_t>(report_.mpc.qp_iterations > 255 ? 255 : report_.mpc.qp_iterations);
    s.fallback = report_.mpc.fallback;
    const double step_s = 1e-9 * static_cast<double>(step_ns);
    if (step_s >= 0.0 && step_s <= 0.65) s.step_time_s = step_s;
    s.overrun_count = static_cast<std::uint16_t>(overruns & 0xFFFFu);
    hal::CanFrame frame;
    if (can::encode(s, id_of(can::kPgnControllerStatus), frame) == can::CodecStatus::kOk) {
      send(frame);
    } else {
      ++counters_.encode_errors;
    }
  }

  FirmwareConfig config_;
  hal::CanBus& bus_;
  const hal::Clock& clock_;
  hal::FleetLink* link_;
  const link::FleetKey* key_;
  std::optional<fleet::FleetLinkClient> client_;
  GnssClock gnss_;
  SensorInputs sensors_;
  FailsafeMonitor monitor_;
  ctl::VesselController controller_;
  mpc::NeighbourSet neighbours_{};
  can::FastPacketReassembler reassembler_;
  SensorFrameDecoder decoder_;
  est::EstimatorHealthReport estimator_health_{};
  std::int64_t last_cycle_ns_ = 0;
  bool started_ = false;
  std::int64_t epoch_ns_ = 0;
  std::int64_t last_tracking_ns_ = 0;
  std::uint8_t command_sequence_ = 0;
  CycleReport report_{};
  LoopCounters counters_{};
};

}  // namespace usv::fw
