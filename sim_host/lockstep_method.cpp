#include "lockstep_method.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "can/codec.hpp"
#include "can/pgn.hpp"
#include "firmware_configs.hpp"

namespace usv::sim {

namespace {

constexpr std::size_t kPlantEndpoint = 0;
/// An address nobody on the simulated bus listens to (unknown-source fault).
constexpr std::uint8_t kUnknownSource = 0x7E;
/// The plant bus's slot for that stranger.
constexpr int kStrangerIndex = kMaxVessels;
static_assert(kStrangerIndex < plant::kMaxPlantVessels, "the stranger needs a slot of its own");
/// Endpoints 1..n: the vessels (the plant's own endpoint 0 is excluded from input faults).
constexpr std::uint32_t vessel_endpoints(int n) { return ((1u << static_cast<unsigned>(n + 1)) - 1u) & ~1u; }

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
        rule.filter.destination_mask = vessel_endpoints(scenario_.vessel_count());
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
  const int n = scenario.vessel_count();
  history_.reserve(static_cast<std::size_t>(std::lround(scenario.duration_s / scenario.period_s) + 2) *
                   static_cast<std::size_t>(n));
  network_ = std::make_unique<hal::MemoryCanNetwork>(clock_, static_cast<std::size_t>(n + 1), options_.seed);
  add_network_faults();
  plant_ = std::make_unique<plant::PlantBus>(network_->endpoint(kPlantEndpoint), kOriginLatitudeDeg, kOriginLongitudeDeg);
  for (int i = 0; i < n; ++i) plant_->add_vessel(i, sensor_address(i), controller_address(i));
  plant_->add_vessel(kStrangerIndex, kUnknownSource, 0xFF);
  for (auto& app : apps_) app.reset();
  for (int i = 0; i < n; ++i) {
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
}

bool LockstepMethod::active(const LockstepFault& f, double t_s, int vessel) const {
  return t_s >= f.start_s && t_s < f.end_s() && (f.vessel < 0 || f.vessel == vessel);
}

void LockstepMethod::publish_sensors(double t_s, const std::array<State, kMaxVessels>& states) {
  for (int i = 0; i < scenario_.vessel_count(); ++i) {
    plant::SensorSelection select;
    for (const LockstepFault& f : options_.faults) {
      if (!active(f, t_s, i)) continue;
      if (f.kind == FaultKind::kGnssOutage) select.position = false;
      if (f.kind == FaultKind::kAttitudeOutage) select.attitude = false;
      if (f.kind == FaultKind::kNan) select.not_available = true;
    }
    plant_->publish(i, states[static_cast<std::size_t>(i)], select);
  }
  for (const LockstepFault& f : options_.faults) {
    if (f.kind != FaultKind::kUnknownSource || !active(f, t_s, 0)) continue;
    // Wild values from a stranger: 5 km away, turning fast, from an address nobody listens to.
    State wild = State::Zero();
    wild[kX] = 5000.0;
    wild[kY] = -5000.0;
    wild[kPsi] = 2.0;
    wild[kR] = 1.0;
    plant_->publish(kStrangerIndex, wild);
  }
}

void LockstepMethod::collect_plant_frames(double t_s) {
  got_command_.fill(false);
  plant::ReceivedFromVessel rx;
  // Bounded: the queue holds at most MemoryCanNetwork::kQueueFrames frames.
  for (std::size_t n = 0; n < hal::MemoryCanNetwork::kQueueFrames && plant_->receive(rx); ++n) {
    if (rx.vessel < 0 || rx.vessel >= scenario_.vessel_count()) continue;
    LockstepVesselStats& st = stats_[static_cast<std::size_t>(rx.vessel)];
    switch (rx.kind) {
      case plant::FrameKind::kCommand:
        ++st.commands_received;
        held_tau_[static_cast<std::size_t>(rx.vessel)] = rx.tau;
        got_command_[static_cast<std::size_t>(rx.vessel)] = true;
        break;
      case plant::FrameKind::kCommandRejected:
        ++st.commands_rejected;
        break;
      case plant::FrameKind::kStatus: {
        StatusRecord rec;
        rec.t_s = t_s;
        rec.vessel = rx.vessel;
        rec.status = rx.status;
        history_.push_back(rec);
        ++st.cycles;
        const can::ControllerMode previous = last_mode_[static_cast<std::size_t>(rx.vessel)];
        if (rec.status.mode == can::ControllerMode::kFailsafe) {
          ++st.failsafe_cycles;
          if (previous != can::ControllerMode::kFailsafe) ++st.failsafe_entries;
        }
        const auto reason = static_cast<std::size_t>(rec.status.reason);
        if (reason < st.reason_cycles.size()) ++st.reason_cycles[reason];
        last_mode_[static_cast<std::size_t>(rx.vessel)] = rec.status.mode;
        break;
      }
      default:
        break;
    }
  }
  for (int i = 0; i < scenario_.vessel_count(); ++i) {
    if (!got_command_[static_cast<std::size_t>(i)]) ++stats_[static_cast<std::size_t>(i)].commands_missing;
  }
}

void LockstepMethod::step(double t_s, const std::array<State, kMaxVessels>& states,
                          const std::array<Input, kMaxVessels>& /*applied*/,
                          std::array<VesselCommand, kMaxVessels>& out) {
  clock_.set_ns(to_ns(t_s));
  publish_sensors(t_s, states);
  // The leader first, so the followers read this cycle's broadcast, as in the offline run.
  for (int i = 0; i < scenario_.vessel_count(); ++i) {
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
  for (int i = 0; i < scenario_.vessel_count(); ++i) out[static_cast<std::size_t>(i)].tau = held_tau_[static_cast<std::size_t>(i)];
}

std::string LockstepMethod::extra_metrics_json(const std::array<std::string, kMaxVessels>& names) const {
  std::string qp = ", \"qp\": {";
  std::string ls = ", \"lockstep\": {";
  char buf[2048];
  for (int i = 0; i < scenario_.vessel_count(); ++i) {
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
                  "\"commands_rejected\": %ld, \"frames_received\": %u, \"frames_ignored\": %u, "
                  "\"decode_errors\": %u, \"samples_rejected\": %u, \"leader_discontinuities\": %u, "
                  "\"heap_allocations_after_start\": %s}",
                  i == 0 ? "" : ", ", names[static_cast<std::size_t>(i)].c_str(), st.cycles, st.failsafe_entries,
                  st.failsafe_cycles, reasons.c_str(), st.commands_received, st.commands_missing,
                  st.commands_rejected, c.frames_received, c.frames_ignored, c.decode_errors,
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
  std::snprintf(buf, sizeof buf, ", \"sensor_encode_failures\": %ld, \"faults\": ", sensor_encode_failures());
  return qp + "}" + ls + buf + faults + "}";
}

std::vector<std::pair<std::string, std::string>> LockstepMethod::extra_files() const {
  return {{"status.csv", status_csv(history_)}};
}

}  // namespace usv::sim
