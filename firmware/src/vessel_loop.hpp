#pragma once
/// One cycle of the vessel's fixed-rate loop, everything after the sleep (architecture.md, "The
/// loop"): drain and decode the bus, assemble the state, failsafe, observer, desired trajectory,
/// one MPC step, commands, leader broadcast, status. No heap, no exceptions, bounded.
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
#include "hal/can_bus.hpp"
#include "hal/clock.hpp"
#include "sensor_inputs.hpp"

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
  std::uint32_t leader_discontinuities = 0;  ///< broadcasts held back: they did not continue the last one
};

class VesselLoop {
 public:
  VesselLoop(const FirmwareConfig& config, hal::CanBus& bus, const hal::Clock& clock)
      : config_(config), bus_(bus), clock_(clock), sensors_(config), monitor_(config.failsafe_hold_s),
        controller_(vessel_controller_settings(config)) {}

  /// Runs one cycle at the clock's current time; bus_down: the driver reports the interface gone.
  const CycleReport& step(std::uint32_t overrun_count = 0, bool bus_down = false) {
    const std::int64_t start_ns = clock_.now_ns();
    if (!started_) {
      started_ = true;
      epoch_ns_ = start_ns;
    }
    ++counters_.cycles;
    drain(start_ns);

    CycleReport& r = report_;
    r.solved = false;
    r.mpc = mpc::MpcStepReport{};
    can::FailsafeReason problem = sensors_.assemble(start_ns, r.chi);
    if (bus_down) problem = can::FailsafeReason::kBusDown;
    if (problem == can::FailsafeReason::kNone && !config_.is_leader()) problem = leader_problem(start_ns);
    r.restarted = monitor_.update(problem, start_ns);
    r.mode = monitor_.mode();
    r.reason = monitor_.reason();
    counters_.failsafe_entries = monitor_.entries();

    Input tau = Input::Zero();
    if (monitor_.tracking()) {
      if (r.restarted) controller_.restart(r.chi);
      const double dt_s = 1e-9 * static_cast<double>(start_ns - last_tracking_ns_);
      last_tracking_ns_ = start_ns;
      r.mission_time_s = controller_.is_leader()
                             ? 1e-9 * static_cast<double>(start_ns - epoch_ns_)
                             : broadcast_.time_s + 1e-9 * static_cast<double>(start_ns - broadcast_rx_ns_);
      const ctl::VesselStep& out =
          controller_.step(r.mission_time_s, r.chi, dt_s, controller_.is_leader() ? nullptr : &broadcast_);
      r.estimate = out.estimate;
      r.mpc = out.mpc;
      r.desired = out.desired;
      r.solved = true;
      tau = out.tau;
      counters_.non_finite_commands = controller_.non_finite_commands();
    }
    r.tau = tau;
    send_commands(tau);
    if (controller_.is_leader() && r.solved) send_broadcast();
    send_status(overrun_count, clock_.now_ns() - start_ns);
    return r;
  }

  /// Zero thrust and moments (shutdown); tracking always restarts from a zero previous input.
  void send_zero_commands() { send_commands(Input::Zero()); }

  const LoopCounters& counters() const { return counters_; }
  const CycleReport& last() const { return report_; }
  const SensorInputs& sensors() const { return sensors_; }
  const can::FastPacketReassembler& reassembler() const { return reassembler_; }
  const ctl::VesselController& controller() const { return controller_; }

 private:
  can::FailsafeReason leader_problem(std::int64_t now_ns) const {
    if (!broadcast_seen_) return can::FailsafeReason::kLeaderStale;
    if (broadcast_bad_) return can::FailsafeReason::kLeaderInvalid;
    if (now_ns - broadcast_rx_ns_ > static_cast<std::int64_t>(std::llround(config_.timeouts.leader_s * 1e9))) {
      return can::FailsafeReason::kLeaderStale;
    }
    return can::FailsafeReason::kNone;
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
    const bool from_sensors = id.source == config_.can.sensors;
    const bool from_leader = !config_.is_leader() && id.source == config_.can.leader;
    if (!from_sensors && !from_leader) {
      ++counters_.frames_ignored;
      return;
    }
    if (can::is_fast_packet(id.pgn)) {
      can::FastPacketReassembler::Completed done{};
      const can::CodecStatus st = reassembler_.push(rx.frame, rx.receive_time_ns, done);
      if (st == can::CodecStatus::kOk) {
        handle_message(done.pgn, from_sensors, from_leader, done.payload, done.length, rx.receive_time_ns);
      } else if (st != can::CodecStatus::kIncomplete) {
        ++counters_.decode_errors;
      }
      return;
    }
    handle_message(id.pgn, from_sensors, from_leader, rx.frame.data.data(), rx.frame.length, rx.receive_time_ns);
  }

  template <class Msg>
  bool decoded(const std::uint8_t* payload, std::size_t length, Msg& msg) {
    if (can::decode(payload, length, msg) == can::CodecStatus::kOk) return true;
    ++counters_.decode_errors;
    return false;
  }

  void handle_message(std::uint32_t pgn, bool from_sensors, bool from_leader, const std::uint8_t* payload,
                      std::size_t length, std::int64_t rx_ns) {
    if (from_sensors) {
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
        default:
          ++counters_.frames_ignored;
          return;
      }
    }
    if (from_leader && pgn == can::kPgnLeaderTrajectory) {
      can::LeaderTrajectory m;
      if (!decoded(payload, length, m)) {
        broadcast_seen_ = true;
        broadcast_bad_ = true;
        return;
      }
      ctl::LeaderBroadcast b;
      b.time_s = 1e-3 * static_cast<double>(m.time_ms);
      b.stride_steps = m.stride_steps;
      b.count = m.count;
      for (int i = 0; i < m.count && i < ctl::kBroadcastMaxPoints; ++i) {
        const can::TrajectoryPoint& p = m.points[static_cast<std::size_t>(i)];
        b.points[static_cast<std::size_t>(i)] = ctl::BroadcastPoint{p.x_m,     p.y_m,         p.vx_mps,
                                                                    p.vy_mps,  p.ax_mps2,     p.ay_mps2,
                                                                    p.heading_rad, p.heading_rate_radps,
                                                                    p.heading_accel_radps2};
      }
      broadcast_seen_ = true;
      broadcast_bad_ = !ctl::broadcast_valid(b);
      if (!broadcast_bad_) accept_broadcast(b, rx_ns);
      return;
    }
    ++counters_.frames_ignored;
  }

  /// Takes a broadcast that continues the current one (ctl::broadcasts_consistent). One that
  /// does not is held as a candidate and counted; the next broadcast that continues the
  /// candidate is taken (the leader really jumped, or the current one was the bad one).
  void accept_broadcast(const ctl::LeaderBroadcast& b, std::int64_t rx_ns) {
    const double h = config_.control.period_s;
    const auto elapsed_s = [rx_ns](std::int64_t since_ns) { return 1e-9 * static_cast<double>(rx_ns - since_ns); };
    const bool continues = !broadcast_taken_ || ctl::broadcasts_consistent(broadcast_, b, h, elapsed_s(broadcast_rx_ns_));
    const bool continues_candidate =
        candidate_held_ && ctl::broadcasts_consistent(candidate_, b, h, elapsed_s(candidate_rx_ns_));
    if (continues || continues_candidate) {
      broadcast_ = b;
      broadcast_rx_ns_ = rx_ns;
      broadcast_taken_ = true;
      candidate_held_ = false;
      return;
    }
    ++counters_.leader_discontinuities;
    candidate_ = b;
    candidate_rx_ns_ = rx_ns;
    candidate_held_ = true;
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

  void send_broadcast() {
    const ctl::LeaderBroadcast& b = controller_.broadcast();
    can::LeaderTrajectory m;
    m.time_ms = static_cast<std::uint32_t>(std::llround(b.time_s * 1e3));
    m.stride_steps = static_cast<std::uint8_t>(b.stride_steps);
    m.count = static_cast<std::uint8_t>(b.count);
    for (int i = 0; i < b.count; ++i) {
      const ctl::BroadcastPoint& p = b.points[static_cast<std::size_t>(i)];
      m.points[static_cast<std::size_t>(i)] = can::TrajectoryPoint{p.x_m,     p.y_m,         p.vx_mps,
                                                                   p.vy_mps,  p.ax_mps2,     p.ay_mps2,
                                                                   p.heading_rad, p.heading_rate_radps,
                                                                   p.heading_accel_radps2};
    }
    const can::CodecStatus st =
        can::encode(m, id_of(can::kPgnLeaderTrajectory), static_cast<std::uint8_t>(trajectory_sequence_++ & 7u), frames_);
    if (st != can::CodecStatus::kOk) {
      ++counters_.encode_errors;
      return;
    }
    for (std::uint8_t i = 0; i < frames_.count; ++i) send(frames_.frames[i]);
  }

  void send_status(std::uint32_t overruns, std::int64_t step_ns) {
    can::ControllerStatus s;
    s.mode = report_.mode;
    s.reason = report_.reason;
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
  SensorInputs sensors_;
  FailsafeMonitor monitor_;
  ctl::VesselController controller_;
  can::FastPacketReassembler reassembler_;
  ctl::LeaderBroadcast broadcast_{};
  bool broadcast_seen_ = false;
  bool broadcast_bad_ = false;
  bool broadcast_taken_ = false;   ///< broadcast_ holds a broadcast
  std::int64_t broadcast_rx_ns_ = 0;
  ctl::LeaderBroadcast candidate_{};  ///< a broadcast that did not continue broadcast_
  bool candidate_held_ = false;
  std::int64_t candidate_rx_ns_ = 0;
  bool started_ = false;
  std::int64_t epoch_ns_ = 0;
  std::int64_t last_tracking_ns_ = 0;
  std::uint8_t command_sequence_ = 0;
  std::uint8_t trajectory_sequence_ = 0;
  can::FastPacketFrames frames_{};
  CycleReport report_{};
  LoopCounters counters_{};
};

}  // namespace usv::fw
