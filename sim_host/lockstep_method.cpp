#include "lockstep_method.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "can/codec.hpp"
#include "can/pgn.hpp"
#include "firmware_configs.hpp"
#include "sensor_frames.hpp"

namespace usv::sim {

namespace {

constexpr std::size_t kPlantEndpoint = 0;
/// An address nobody on the simulated bus listens to (unknown-source fault).
constexpr std::uint8_t kUnknownSource = 0x7E;
/// Endpoints 1..3: the vessels (the plant's own endpoint 0 is excluded from input faults).
constexpr std::uint32_t kVesselEndpoints = 0b1110u;

std::int64_t to_ns(double t_s) { return static_cast<std::int64_t>(std::llround(t_s * 1e9)); }

}  // namespace

LockstepMethod::LockstepMethod(const LockstepOptions& options) : options_(options) {}

LockstepMethod::~LockstepMethod() = default;

void LockstepMethod::add_network_faults() {
  for (const LockstepFault& f : options_.faults) {
    hal::FaultRule rule;
    rule.filter.start_ns = to_ns(f.start_s);
    rule.filter.end_ns = f.duration_s >= 1e8 ? rule.filter.end_ns : to_ns(f.end_s());
    switch (f.kind) {
      case FaultKind::kDrop:
        rule.settings.drop_probability = f.percent / 100.0;
        network_->add_fault_rule(rule);
        break;
      case FaultKind::kCorrupt:
        // The CAN CRC stops corrupted frames on a real bus; what passes it reaches the firmware's
        // input checks, which this fault exercises (the plant's actuators are not under test).
        rule.settings.corrupt_probability = f.percent / 100.0;
        rule.filter.destination_mask = kVesselEndpoints;
        network_->add_fault_rule(rule);
        break;
      case FaultKind::kDuplicateFast:
        rule.settings.duplicate_probability = f.percent / 100.0;
        rule.filter.pgn = can::kPgnLeaderTrajectory;
        network_->add_fault_rule(rule);
        rule.filter.pgn = can::kPgnSpeedComponents;
        network_->add_fault_rule(rule);
        break;
      case FaultKind::kLeaderOutage:
        rule.settings.drop_probability = 1.0;
        rule.filter.pgn = can::kPgnLeaderTrajectory;
        network_->add_fault_rule(rule);
        break;
      default:
        break;  // sensor faults act where the frames are made
    }
  }
}

void LockstepMethod::reset(const Scenario& scenario) {
  scenario_ = scenario;
  clock_.set_ns(0);
  history_.clear();
  history_.reserve(static_cast<std::size_t>(std::lround(scenario.duration_s / scenario.period_s) + 2) * kVesselCount);
  network_ = std::make_unique<hal::MemoryCanNetwork>(clock_, kVesselCount + 1, options_.seed);
  add_network_faults();
  for (int i = 0; i < kVesselCount; ++i) {
    std::string error;
    const std::optional<fw::FirmwareConfig> config =
        fw::parse_firmware_config(firmware_config_text(scenario, i), std::string("lockstep-") + kVesselNames[i], error);
    if (!config) {
      std::fprintf(stderr, "usv-sim: internal error: %s\n", error.c_str());
      std::abort();
    }
    apps_[static_cast<std::size_t>(i)] =
        fw::VesselApp::create(*config, network_->endpoint(static_cast<std::size_t>(i + 1)), clock_);
    held_tau_[static_cast<std::size_t>(i)] = Input::Zero();
    last_mode_[static_cast<std::size_t>(i)] = can::ControllerMode::kStartup;
    stats_[static_cast<std::size_t>(i)] = LockstepVesselStats{};
  }
  sid_ = 0;
  fast_sequence_ = 0;
  sensor_encode_failures_ = 0;
}

bool LockstepMethod::active(const LockstepFault& f, double t_s, int vessel) const {
  return t_s >= f.start_s && t_s < f.end_s() && (f.vessel < 0 || f.vessel == vessel);
}

void LockstepMethod::publish_sensors(double t_s, const std::array<State, kVesselCount>& states) {
  hal::CanBus& bus = network_->endpoint(kPlantEndpoint);
  for (int i = 0; i < kVesselCount; ++i) {
    SensorSelection select;
    for (const LockstepFault& f : options_.faults) {
      if (!active(f, t_s, i)) continue;
      if (f.kind == FaultKind::kGnssOutage) select.position = false;
      if (f.kind == FaultKind::kAttitudeOutage) select.attitude = false;
      if (f.kind == FaultKind::kNan) select.not_available = true;
    }
    SensorFrames frames{};
    int failures = 0;
    const int n = sensor_frames(states[static_cast<std::size_t>(i)], sensor_address(i), sid_, kOriginLatitudeDeg,
                                kOriginLongitudeDeg, select, fast_sequence_, frames, failures);
    sensor_encode_failures_ += failures;
    for (int k = 0; k < n; ++k) bus.send(frames[static_cast<std::size_t>(k)]);
  }
  for (const LockstepFault& f : options_.faults) {
    if (f.kind != FaultKind::kUnknownSource || !active(f, t_s, 0)) continue;
    // Wild values from a stranger: 5 km away, turning fast, from an address nobody listens to.
    State wild = State::Zero();
    wild[kX] = 5000.0;
    wild[kY] = -5000.0;
    wild[kPsi] = 2.0;
    wild[kR] = 1.0;
    SensorFrames frames{};
    int failures = 0;
    const int n = sensor_frames(wild, kUnknownSource, sid_, kOriginLatitudeDeg, kOriginLongitudeDeg, SensorSelection{},
                                fast_sequence_, frames, failures);
    for (int k = 0; k < n; ++k) bus.send(frames[static_cast<std::size_t>(k)]);
  }
  sid_ = static_cast<std::uint8_t>((sid_ + 1) % 250);
  fast_sequence_ = static_cast<std::uint8_t>((fast_sequence_ + 1) & 7u);
}

void LockstepMethod::collect_plant_frames(double t_s) {
  got_command_.fill(false);
  hal::CanBus& bus = network_->endpoint(kPlantEndpoint);
  hal::ReceivedFrame rx;
  // Bounded: the queue holds at most MemoryCanNetwork::kQueueFrames frames.
  for (std::size_t n = 0; n < hal::MemoryCanNetwork::kQueueFrames; ++n) {
    if (bus.receive(rx) != hal::CanStatus::kOk) break;
    const can::Identifier id = can::unpack_identifier(rx.frame.id);
    int vessel = -1;
    for (int i = 0; i < kVesselCount; ++i) {
      if (id.source == controller_address(i)) vessel = i;
    }
    if (vessel < 0) continue;
    LockstepVesselStats& st = stats_[static_cast<std::size_t>(vessel)];
    if (id.pgn == can::kPgnForceCommand) {
      can::ForceCommand cmd;
      if (can::decode(rx.frame.data.data(), rx.frame.length, cmd) != can::CodecStatus::kOk) continue;
      const bool finite = cmd.tau_u_n && cmd.tau_p_nm && cmd.tau_r_nm && std::isfinite(*cmd.tau_u_n) &&
                          std::isfinite(*cmd.tau_p_nm) && std::isfinite(*cmd.tau_r_nm);
      if (!finite) {
        ++st.non_finite_commands;
        continue;
      }
      ++st.commands_received;
      held_tau_[static_cast<std::size_t>(vessel)] = Input(*cmd.tau_u_n, *cmd.tau_p_nm, *cmd.tau_r_nm);
      got_command_[static_cast<std::size_t>(vessel)] = true;
    } else if (id.pgn == can::kPgnControllerStatus) {
      StatusRecord rec;
      rec.t_s = t_s;
      rec.vessel = vessel;
      if (can::decode(rx.frame.data.data(), rx.frame.length, rec.status) != can::CodecStatus::kOk) continue;
      history_.push_back(rec);
      ++st.cycles;
      const can::ControllerMode previous = last_mode_[static_cast<std::size_t>(vessel)];
      if (rec.status.mode == can::ControllerMode::kFailsafe) {
        ++st.failsafe_cycles;
        if (previous != can::ControllerMode::kFailsafe) ++st.failsafe_entries;
      }
      const auto reason = static_cast<std::size_t>(rec.status.reason);
      if (reason < st.reason_cycles.size()) ++st.reason_cycles[reason];
      last_mode_[static_cast<std::size_t>(vessel)] = rec.status.mode;
    }
  }
  for (int i = 0; i < kVesselCount; ++i) {
    if (!got_command_[static_cast<std::size_t>(i)]) ++stats_[static_cast<std::size_t>(i)].commands_missing;
  }
}

void LockstepMethod::step(double t_s, const std::array<State, kVesselCount>& states,
                          const std::array<Input, kVesselCount>& /*applied*/,
                          std::array<VesselCommand, kVesselCount>& out) {
  clock_.set_ns(to_ns(t_s));
  publish_sensors(t_s, states);
  // The leader first, so the followers read this cycle's broadcast, as in the offline run.
  for (int i = 0; i < kVesselCount; ++i) {
    LockstepVesselStats& st = stats_[static_cast<std::size_t>(i)];
    const std::uint64_t allocations_before = options_.allocation_count != nullptr ? options_.allocation_count() : 0;
    const fw::CycleReport& r = apps_[static_cast<std::size_t>(i)]->step();
    // The first cycle is the application's start-up; from the second on the loop must not allocate.
    if (options_.allocation_count != nullptr && st.cycles > 0) {
      st.heap_allocations_after_start += static_cast<long>(options_.allocation_count() - allocations_before);
    }
    out[static_cast<std::size_t>(i)].desired = r.solved ? r.desired : states[static_cast<std::size_t>(i)];
    out[static_cast<std::size_t>(i)].estimate = r.estimate;
    if (r.solved) {
      ++st.solves;
      st.not_optimal += r.mpc.qp_status == qp::QpStatus::kOptimal ? 0 : 1;
      st.fallbacks += r.mpc.fallback ? 1 : 0;
      st.fallbacks_after_5s += (r.mpc.fallback && t_s > 5.0) ? 1 : 0;
      st.iterations_total += r.mpc.qp_iterations;
      st.iterations_max = std::max(st.iterations_max, r.mpc.qp_iterations);
    }
  }
  collect_plant_frames(t_s);
  for (int i = 0; i < kVesselCount; ++i) out[static_cast<std::size_t>(i)].tau = held_tau_[static_cast<std::size_t>(i)];
}

std::string LockstepMethod::extra_metrics_json(const std::array<std::string, kVesselCount>& names) const {
  std::string qp = ", \"qp\": {";
  std::string ls = ", \"lockstep\": {";
  char buf[2048];
  for (int i = 0; i < kVesselCount; ++i) {
    const LockstepVesselStats& st = stats_[static_cast<std::size_t>(i)];
    const fw::LoopCounters& c = apps_[static_cast<std::size_t>(i)]->counters();
    const double solves = st.solves > 0 ? static_cast<double>(st.solves) : 1.0;
    std::snprintf(buf, sizeof buf,
                  "%s\"%s\": {\"solves\": %ld, \"not_optimal\": %ld, \"fallbacks\": %ld, \"fallbacks_after_5s\": %ld, "
                  "\"max_iterations\": %d, \"mean_iterations\": %.6g}",
                  i == 0 ? "" : ", ", names[static_cast<std::size_t>(i)].c_str(), st.solves, st.not_optimal,
                  st.fallbacks, st.fallbacks_after_5s, st.iterations_max, static_cast<double>(st.iterations_total) / solves);
    qp += buf;
    std::string reasons = "{";
    for (std::size_t r = 0; r < st.reason_cycles.size(); ++r) {
      if (st.reason_cycles[r] == 0 || r == 0) continue;
      std::snprintf(buf, sizeof buf, "%s\"%s\": %ld", reasons.size() > 1 ? ", " : "",
                    can::to_string(static_cast<can::FailsafeReason>(r)), st.reason_cycles[r]);
      reasons += buf;
    }
    reasons += "}";
    std::snprintf(buf, sizeof buf,
                  "%s\"%s\": {\"status_frames\": %ld, \"failsafe_entries\": %ld, \"failsafe_cycles\": %ld, "
                  "\"failsafe_reason_cycles\": %s, \"commands_received\": %ld, \"commands_missing\": %ld, "
                  "\"non_finite_commands\": %ld, \"frames_received\": %u, \"frames_ignored\": %u, "
                  "\"decode_errors\": %u, \"samples_rejected\": %u, \"leader_discontinuities\": %u, "
                  "\"heap_allocations_after_start\": %s}",
                  i == 0 ? "" : ", ", names[static_cast<std::size_t>(i)].c_str(), st.cycles, st.failsafe_entries,
                  st.failsafe_cycles, reasons.c_str(), st.commands_received, st.commands_missing,
                  st.non_finite_commands, c.frames_received, c.frames_ignored, c.decode_errors,
                  apps_[static_cast<std::size_t>(i)]->sensors().rejected(), c.leader_discontinuities,
                  options_.allocation_count != nullptr ? std::to_string(st.heap_allocations_after_start).c_str() : "null");
    ls += buf;
  }
  std::string faults = "[";
  for (const LockstepFault& f : options_.faults) {
    std::snprintf(buf, sizeof buf, "%s{\"kind\": \"%s\", \"percent\": %.6g, \"start_s\": %.6g, \"end_s\": %.6g, \"vessel\": %d}",
                  faults.size() > 1 ? ", " : "", to_string(f.kind), f.percent, f.start_s, std::min(f.end_s(), 1e9),
                  f.vessel);
    faults += buf;
  }
  faults += "]";
  // The fault list grows with the run (a soak has dozens): appended, not formatted into buf.
  std::snprintf(buf, sizeof buf, ", \"sensor_encode_failures\": %ld, \"faults\": ", sensor_encode_failures_);
  return qp + "}" + ls + buf + faults + "}";
}

std::vector<std::pair<std::string, std::string>> LockstepMethod::extra_files() const {
  std::string csv = "t_s,vessel,mode,reason,solver_status,solver_iterations,fallback,step_time_s\n";
  char buf[256];
  for (const StatusRecord& r : history_) {
    std::snprintf(buf, sizeof buf, "%.3f,%s,%s,%s,%u,%u,%d,%.6f\n", r.t_s, kVesselNames[static_cast<std::size_t>(r.vessel)],
                  can::to_string(r.status.mode), can::to_string(r.status.reason), r.status.solver_status,
                  r.status.solver_iterations, r.status.fallback ? 1 : 0, r.status.step_time_s.value_or(-1.0));
    csv += buf;
  }
  return {{"status.csv", csv}};
}

}  // namespace usv::sim
