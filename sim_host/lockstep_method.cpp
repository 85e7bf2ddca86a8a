#include "lockstep_method.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "can/codec.hpp"
#include "can/pgn.hpp"
#include "firmware_configs.hpp"
#include "link_metrics.hpp"

namespace usv::sim {

namespace {

/// An address nobody on a vessel's bus listens to (unknown-source fault).
constexpr std::uint8_t kUnknownSource = 0x7E;
/// The plant bus's slot for that stranger.
constexpr int kStrangerIndex = kMaxVessels;
static_assert(kStrangerIndex < plant::kMaxPlantVessels, "the stranger needs a slot of its own");
static_assert(kMaxVessels <= plant::kMaxSeparateVessels, "every vessel has a bus");
/// The vessel's endpoint of its bus (the plant's own endpoint 0 is excluded from input faults).
constexpr std::uint32_t kVesselEndpointMask = 1u << plant::SeparateBuses::kVesselEndpoint;

std::int64_t to_ns(double t_s) { return static_cast<std::int64_t>(std::llround(t_s * 1e9)); }

}  // namespace

LockstepMethod::LockstepMethod(const LockstepOptions& options) : options_(options) {}

LockstepMethod::~LockstepMethod() = default;

void LockstepMethod::add_network_faults() {
  hal::LinkImpairment all = options_.link;
  for (const LockstepFault& f : options_.faults) {
    if (f.kind == FaultKind::kLinkBlackout && all.blackout_count < hal::kMaxBlackouts) {
      all.blackouts[all.blackout_count++] = hal::BlackoutWindow{f.start_s, std::min(f.end_s(), hal::kMaxBlackoutTimeS)};
    }
  }
  hal::LinkImpairment leader_out = all;
  for (const LockstepFault& f : options_.faults) {
    hal::FaultRule rule;
    rule.filter.start_ns = to_ns(f.start_s);
    rule.filter.end_ns = f.duration_s >= 1e8 ? rule.filter.end_ns : to_ns(f.end_s());
    for (int i = 0; i < scenario_.vessel_count(); ++i) {
      hal::MemoryCanNetwork& bus = buses_->bus_network(i);
      switch (f.kind) {
        case FaultKind::kDrop:
          rule.settings.drop_probability = f.percent / 100.0;
          bus.add_fault_rule(rule);
          break;
        case FaultKind::kCorrupt:
          // The CAN CRC stops corrupted frames on a real bus; what passes it reaches the firmware's
          // input checks, which this fault exercises (the plant's actuators are not under test).
          rule.settings.corrupt_probability = f.percent / 100.0;
          rule.filter.destination_mask = kVesselEndpointMask;
          bus.add_fault_rule(rule);
          break;
        case FaultKind::kDuplicateFast:
          rule.settings.duplicate_probability = f.percent / 100.0;
          rule.filter.pgn = can::kPgnSpeedComponents;
          bus.add_fault_rule(rule);
          break;
        default:
          break;  // sensor faults act where the frames are made, link faults on the link
      }
    }
    // The leader's datagrams do not reach the followers: a blackout of its sending pairs.
    if (f.kind == FaultKind::kLeaderOutage && leader_out.blackout_count < hal::kMaxBlackouts) {
      leader_out.blackouts[leader_out.blackout_count++] =
          hal::BlackoutWindow{f.start_s, std::min(f.end_s(), hal::kMaxBlackoutTimeS)};
    }
  }
  buses_->link_network().set_impairment_all(all);
  for (int j = 1; j < scenario_.vessel_count(); ++j) {
    buses_->link_network().set_impairment(0, static_cast<std::size_t>(j), leader_out);
  }
}

long LockstepMethod::sensor_encode_failures() const {
  long n = 0;
  if (!buses_) return 0;
  for (int i = 0; i < buses_->vessels(); ++i) n += buses_->plant(i).counters().sensor_encode_failures;
  return n;
}

void LockstepMethod::reset(const Scenario& scenario) {
  scenario_ = scenario;
  clock_.set_ns(0);
  history_.clear();
  const int n = scenario.vessel_count();
  history_.reserve(static_cast<std::size_t>(std::lround(scenario.duration_s / scenario.period_s) + 2) *
                   static_cast<std::size_t>(n));
  for (auto& app : apps_) app.reset();
  buses_.reset();
  plant::SeparateBusesOptions bus_options;
  bus_options.vessels = n;
  bus_options.seed = options_.seed;
  bus_options.origin_latitude_deg = kOriginLatitudeDeg;
  bus_options.origin_longitude_deg = kOriginLongitudeDeg;
  for (const LockstepFault& f : options_.faults) {
    bus_options.air = bus_options.air || f.kind == FaultKind::kLinkForge || f.kind == FaultKind::kLinkReplay;
  }
  for (int i = 0; i < n; ++i) {
    bus_options.clock_offset_ns[static_cast<std::size_t>(i)] = options_.clock_offset_ns[static_cast<std::size_t>(i)];
    bus_options.clock_drift_ppm[static_cast<std::size_t>(i)] = options_.clock_drift_ppm[static_cast<std::size_t>(i)];
  }
  buses_ = std::make_unique<plant::SeparateBuses>(clock_, bus_options);
  add_network_faults();
  attacker_.reset();
  if (buses_->has_air()) attacker_ = std::make_unique<LinkAttacker>(buses_->air_link(), buses_->key(), 1, n);
  for (int i = 0; i < n; ++i) {
    buses_->add_vessel(i, sensor_address(i), controller_address(i));
    buses_->plant(i).add_vessel(kStrangerIndex, kUnknownSource, 0xFF);
  }
  for (int i = 0; i < n; ++i) {
    std::string error;
    std::string text = firmware_config_text(scenario, i);
    if (options_.sensing) text += fw::estimator_config_text(declarations_for(options_.sensing->profile));
    const std::optional<fw::FirmwareConfig> config =
        fw::parse_firmware_config(text, std::string("lockstep-") + kVesselNames[i], error);
    if (!config) {
      std::fprintf(stderr, "usv-sim: internal error: %s\n", error.c_str());
      std::abort();
    }
    apps_[static_cast<std::size_t>(i)] = fw::VesselApp::create(*config, buses_->vessel_bus(i), buses_->vessel_clock(i),
                                                               &buses_->vessel_link(i), &buses_->key());
    held_tau_[static_cast<std::size_t>(i)] = Input::Zero();
    last_mode_[static_cast<std::size_t>(i)] = can::ControllerMode::kStartup;
    stats_[static_cast<std::size_t>(i)] = LockstepVesselStats{};
  }
  if (options_.sensing) samples_.reset(*options_.sensing, scenario);
  substep_base_s_ = 0.0;
  substep_count_ = 0;
}

void LockstepMethod::after_substep(const std::array<State, kMaxVessels>& states,
                                   const std::array<Input, kMaxVessels>& /*applied*/, double dt_s) {
  if (!options_.sensing) return;
  ++substep_count_;
  const double t_s = substep_base_s_ + substep_count_ * dt_s;
  clock_.set_ns(to_ns(t_s));
  samples_.observe(t_s, states);
  publish_samples(t_s, states);
}

void LockstepMethod::publish_samples(double t_s, const std::array<State, kMaxVessels>& /*states*/) {
  const auto withhold = [this](int i, const plant::SensorSample& sample) {
    const bool gnss = sample.message == plant::SensorMessage::kGnssPosition ||
                      sample.message == plant::SensorMessage::kPositionRapid ||
                      sample.message == plant::SensorMessage::kCogSog;
    const bool attitude =
        sample.message == plant::SensorMessage::kHeading || sample.message == plant::SensorMessage::kAttitude;
    return std::ranges::any_of(options_.faults, [&](const LockstepFault& f) {
      return active(f, sample.measured_s, i) &&
             ((f.kind == FaultKind::kGnssOutage && gnss) || (f.kind == FaultKind::kAttitudeOutage && attitude));
    });
  };
  samples_.publish_received(
      t_s, [this](int i) -> plant::PlantBus& { return buses_->plant(i); }, withhold,
      [](int, const plant::SensorSample&, int) {});
}

bool LockstepMethod::active(const LockstepFault& f, double t_s, int vessel) const {
  return t_s >= f.start_s && t_s < f.end_s() && (f.vessel < 0 || f.vessel == vessel);
}

void LockstepMethod::publish_sensors(double t_s, const std::array<State, kMaxVessels>& states) {
  buses_->publish_time_if_due();
  for (int i = 0; i < scenario_.vessel_count(); ++i) {
    plant::SensorSelection select;
    for (const LockstepFault& f : options_.faults) {
      if (!active(f, t_s, i)) continue;
      if (f.kind == FaultKind::kGnssOutage) select.position = false;
      if (f.kind == FaultKind::kAttitudeOutage) select.attitude = false;
      if (f.kind == FaultKind::kNan) select.not_available = true;
    }
    buses_->plant(i).publish(i, states[static_cast<std::size_t>(i)], select);
  }
  for (const LockstepFault& f : options_.faults) {
    if (f.kind != FaultKind::kUnknownSource || !active(f, t_s, 0)) continue;
    // Wild values from a stranger: 5 km away, turning fast, from an address nobody listens to.
    State wild = State::Zero();
    wild[kX] = 5000.0;
    wild[kY] = -5000.0;
    wild[kPsi] = 2.0;
    wild[kR] = 1.0;
    for (int i = 0; i < scenario_.vessel_count(); ++i) buses_->plant(i).publish(kStrangerIndex, wild);
  }
}

void LockstepMethod::collect_plant_frames(double t_s) {
  got_command_.fill(false);
  plant::ReceivedFromVessel rx;
  for (int bus = 0; bus < scenario_.vessel_count(); ++bus) {
    // Bounded: each queue holds at most MemoryCanNetwork::kQueueFrames frames.
    for (std::size_t n = 0; n < hal::MemoryCanNetwork::kQueueFrames && buses_->plant(bus).receive(rx); ++n) {
      if (rx.vessel == bus) take_plant_frame(rx, t_s);
    }
  }
  for (int i = 0; i < scenario_.vessel_count(); ++i) {
    if (!got_command_[static_cast<std::size_t>(i)]) ++stats_[static_cast<std::size_t>(i)].commands_missing;
  }
}

void LockstepMethod::take_plant_frame(const plant::ReceivedFromVessel& rx, double t_s) {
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

void LockstepMethod::step(double t_s, const std::array<State, kMaxVessels>& states,
                          const std::array<Input, kMaxVessels>& /*applied*/,
                          std::array<VesselCommand, kMaxVessels>& out) {
  clock_.set_ns(to_ns(t_s));
  substep_base_s_ = t_s;
  substep_count_ = 0;
  if (options_.sensing) {
    buses_->publish_time_if_due();
    if (t_s == 0.0) publish_samples(t_s, states);
  } else {
    publish_sensors(t_s, states);
  }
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
  attack(t_s);
  for (int i = 0; i < scenario_.vessel_count(); ++i) out[static_cast<std::size_t>(i)].tau = held_tau_[static_cast<std::size_t>(i)];
}

void LockstepMethod::attack(double t_s) {
  if (!attacker_) return;
  attacker_->listen();
  for (const LockstepFault& f : options_.faults) {
    if (!active(f, t_s, 0)) continue;
    if (f.kind == FaultKind::kLinkForge) {
      // Where the attacker wants the followers: the leader's trajectory 50 m to the east.
      ctl::LeaderBroadcast displaced = apps_[0]->loop().controller().broadcast();
      for (ctl::BroadcastPoint& p : displaced.points) p.y_m += 50.0;
      attacker_->forge(displaced, plant::kGnssEpochNs + clock_.now_ns());
    }
    if (f.kind == FaultKind::kLinkReplay) attacker_->replay();
  }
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
  char buf2[96];
  std::snprintf(buf2, sizeof buf2, ", \"sensor_encode_failures\": %ld, \"faults\": ", sensor_encode_failures());
  std::array<const fleet::FleetLinkClient*, kMaxVessels> clients{};
  for (int i = 0; i < scenario_.vessel_count(); ++i) {
    const auto& c = apps_[static_cast<std::size_t>(i)]->loop().link();
    clients[static_cast<std::size_t>(i)] = c ? &*c : nullptr;
  }
  std::string link = link_metrics_json(clients, scenario_.vessel_count(), names, buses_->link_network(), options_.link_spec);
  if (attacker_) {
    const AttackerCounters& a = attacker_->counters();
    std::snprintf(buf, sizeof buf, ", \"attacker\": {\"heard\": %ld, \"forged_sent\": %ld, \"replayed_sent\": %ld}",
                  a.heard, a.forged_sent, a.replayed_sent);
    link += buf;
  }
  std::string estimation;
  if (options_.sensing) {
    estimation = ", \"sensors\": \"" + options_.sensing->name + "\", \"sensor_seed\": " +
                 std::to_string(options_.sensing->seed) + ", \"sensing\": {" + samples_.counters_json(names) +
                 "}, \"estimation\": {";
    for (int i = 0; i < scenario_.vessel_count(); ++i) {
      const fw::VesselLoop& loop = apps_[static_cast<std::size_t>(i)]->loop();
      std::snprintf(buf, sizeof buf, "%s\"%s\": {\"measurements_refused\": %u, ", i == 0 ? "" : ", ",
                    names[static_cast<std::size_t>(i)].c_str(), loop.counters().measurements_refused);
      estimation += buf + estimator_counters_json(*loop.controller().estimator()) + "}";
    }
    estimation += "}";
  }
  return qp + "}" + ls + buf2 + faults + "}" + link + estimation;
}

std::vector<std::pair<std::string, std::string>> LockstepMethod::extra_files() const {
  return {{"status.csv", status_csv(history_)}};
}

}  // namespace usv::sim
