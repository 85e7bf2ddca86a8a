#include "firmware_config.hpp"

#include <algorithm>
#include <array>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "can/command_messages.hpp"
#include "key_value_file.hpp"
#include "shared_keys.hpp"

namespace usv::fw {

namespace {

/// One number of the estimator's declarations (docs/firmware.md, "Estimator").
struct EstimatorKey {
  std::string key;
  double* value;
  bounds::Range range;
};

constexpr bounds::Range kSensorSigma{0.0, 100.0, true, false};

/// Which sensors are fitted: `estimator.<name> = on|off`.
constexpr std::array<const char*, 4> kEstimatorSensorKeys = {"estimator.heading", "estimator.attitude",
                                                            "estimator.rate_of_turn", "estimator.roll_rate"};

/// The keys and where each value goes in x.
std::vector<EstimatorKey> estimator_keys(SensorDeclarations& x) {
  return {{"estimator.gnss_latency_s", &x.gnss_latency_s, bounds::kSensorLatencyS},
          {"estimator.gnss_rate_hz", &x.gnss_rate_hz, bounds::kSensorRateHz},
          {"estimator.position_sigma_gnss_m", &x.position_sigma_by_method_m[1], kSensorSigma},
          {"estimator.position_sigma_dgnss_m", &x.position_sigma_by_method_m[2], kSensorSigma},
          {"estimator.position_sigma_precise_m", &x.position_sigma_by_method_m[3], kSensorSigma},
          {"estimator.position_sigma_rtk_fixed_m", &x.position_sigma_by_method_m[4], kSensorSigma},
          {"estimator.position_sigma_rtk_float_m", &x.position_sigma_by_method_m[5], kSensorSigma},
          {"estimator.position_rapid_sigma_m", &x.position_rapid_sigma_m, kSensorSigma},
          {"estimator.gnss_wander_sigma_m", &x.gnss_wander_sigma_m, bounds::kGnssSigmaM},
          {"estimator.gnss_wander_time_s", &x.gnss_wander_time_s, bounds::kGnssWanderTimeS},
          {"estimator.velocity_sigma_mps", &x.velocity_sigma_mps, kSensorSigma},
          {"estimator.cog_floor_rad", &x.cog_floor_rad, kSensorSigma},
          {"estimator.heading_latency_s", &x.heading_latency_s, bounds::kSensorLatencyS},
          {"estimator.heading_sigma_rad", &x.heading_sigma_rad, kSensorSigma},
          {"estimator.attitude_latency_s", &x.attitude_latency_s, bounds::kSensorLatencyS},
          {"estimator.roll_sigma_rad", &x.roll_sigma_rad, kSensorSigma},
          {"estimator.attitude_yaw_sigma_rad", &x.attitude_yaw_sigma_rad, kSensorSigma},
          {"estimator.rate_of_turn_latency_s", &x.rate_of_turn_latency_s, bounds::kSensorLatencyS},
          {"estimator.rate_of_turn_sigma_radps", &x.rate_of_turn_sigma_radps, kSensorSigma},
          {"estimator.roll_rate_latency_s", &x.roll_rate_latency_s, bounds::kSensorLatencyS},
          {"estimator.roll_rate_sigma_radps", &x.roll_rate_sigma_radps, kSensorSigma},
          {"estimator.water_speed_latency_s", &x.water_speed_latency_s, bounds::kSensorLatencyS},
          {"estimator.water_speed_sigma_mps", &x.water_speed_sigma_mps, kSensorSigma},
          {"estimator.log_latency_s", &x.log_latency_s, bounds::kSensorLatencyS},
          {"estimator.log_sigma_mps", &x.log_sigma_mps, kSensorSigma},
          {"estimator.gyro_bias_sigma_radps", &x.gyro_bias_sigma_radps, kSensorSigma},
          {"estimator.gyro_bias_walk_rad2ps3", &x.gyro_bias_walk_psd_rad2ps3, bounds::kGyroBiasWalk},
          {"estimator.position_sigma_limit_m", &x.position_sigma_limit_m, bounds::kPositionSigmaLimitM}};
}

std::set<std::string> known_keys() {
  std::set<std::string> keys = {"vessel",
                                "offset_m",
                                "reconfigure.at_s",
                                "reconfigure.offset_m",
                                "variant",
                                "q_diagonal",
                                "period_s",
                                "td_speed_factor_radps",
                                "td_trigger_m",
                                "separation_m",
                                "observer",
                                "observer.gain_scale",
                                "can.controller_address",
                                "can.sensor_address",
                                "can.leader_address",
                                "timeout.position_s",
                                "timeout.attitude_s",
                                "timeout.rate_of_turn_s",
                                "timeout.speed_s",
                                "timeout.roll_rate_s",
                                "link.transport",
                                "link.bind",
                                "link.peers",
                                "link.multicast",
                                "link.key_file",
                                "link.fleet_id",
                                "link.vessels",
                                "link.leader_id",
                                "link.max_age_s",
                                "link.degraded_after_s",
                                "link.failsafe_after_s",
                                "failsafe.hold_s",
                                "origin.latitude_deg",
                                "origin.longitude_deg",
                                "allocation",
                                "allocation.max_thrust_n",
                                "allocation.rudder_moment_nm_per_rad",
                                "allocation.max_rudder_rad",
                                "allocation.thruster_identifier",
                                "allocation.rudder_instance",
                                "allocation.thruster_timeout_s",
                                "rt.lock_memory",
                                "rt.fifo_priority",
                                "rt.cpu",
                                "can.max_frames_per_cycle",
                                "estimator"};
  SensorDeclarations defaults;
  for (const EstimatorKey& k : estimator_keys(defaults)) keys.insert(k.key);
  for (const char* k : kEstimatorSensorKeys) keys.insert(k);
  const std::set<std::string> model = cfg::vessel_param_keys("model.");
  keys.insert(model.begin(), model.end());
  keys.insert(cfg::leader_path_keys().begin(), cfg::leader_path_keys().end());
  return keys;
}

bool read_address(cfg::KeyValueFile& f, const std::string& key, std::uint8_t& out) {
  long v = 0;
  if (!f.integer_in(key, false, bounds::kCanAddress, v)) return !f.failed();
  out = static_cast<std::uint8_t>(v);
  return true;
}

bool read_bool(cfg::KeyValueFile& f, const std::string& key, bool& out) {
  std::string word;
  if (!f.choice(key, false, {"on", "off"}, word)) return !f.failed();
  out = word == "on";
  return true;
}

// The 128006 command timeout: 5 ms steps up to 1.26 s (docs/can.md). A value between two steps is
// refused here rather than rounded by the codec, so the timeout on the bus is the one configured.
void read_thruster_timeout(cfg::KeyValueFile& f, double period_s, std::optional<double>& out) {
  const char* key = "allocation.thruster_timeout_s";
  if (!f.has(key)) return;
  double t = 0.0;
  if (!f.number_in(key, false, bounds::Range{can::kThrusterTimeoutResolutionS, can::kThrusterTimeoutMaxS}, t)) return;
  const double steps = t / can::kThrusterTimeoutResolutionS;
  if (std::fabs(steps - std::round(steps)) > 1e-6) {
    f.fail(key, "must be a multiple of 0.005 s (the 128006 command timeout resolution), got '" + f.text(key) + "'");
    return;
  }
  if (t <= period_s) {
    f.fail(key, "must be longer than period_s (the thruster would stop between two orders), got '" + f.text(key) +
                    "'");
    return;
  }
  out = t;
}

/// "ADDRESS:PORT" (a numeric IPv4 address: the link does no name lookup).
bool parse_endpoint(std::string_view text, std::string& address, std::uint16_t& port) {
  while (!text.empty() && text.front() == ' ') text.remove_prefix(1);
  while (!text.empty() && text.back() == ' ') text.remove_suffix(1);
  const std::size_t colon = text.rfind(':');
  long p = 0;
  if (colon == std::string_view::npos || colon == 0 || !cfg::parse_integer(text.substr(colon + 1), p) ||
      !bounds::contains(bounds::kUdpPort, p)) {
    return false;
  }
  address = std::string(text.substr(0, colon));
  port = static_cast<std::uint16_t>(p);
  return true;
}

void read_link(cfg::KeyValueFile& f, FirmwareConfig& c) {
  std::string transport = "none";
  f.choice("link.transport", false, {"none", "udp"}, transport);
  if (f.failed()) return;
  c.link.transport = transport == "udp" ? LinkConfig::Transport::kUdp : LinkConfig::Transport::kNone;
  long v = 0;
  if (f.integer_in("link.fleet_id", false, bounds::kFleetId, v)) c.link.fleet_id = static_cast<std::uint16_t>(v);
  if (!f.failed() && f.integer_in("link.vessels", false, bounds::kFleetVessels, v)) c.link.vessel_count = static_cast<int>(v);
  if (!f.failed() && f.integer_in("link.leader_id", false, bounds::kVessel, v)) c.link.leader_id = static_cast<int>(v);
  if (!f.failed()) f.number_in("link.max_age_s", false, bounds::kLinkMaxAgeS, c.link.max_age_s);
  if (!f.failed()) f.number_in("link.degraded_after_s", false, bounds::kLinkDegradedAfterS, c.link.leader.degraded_after_s);
  if (!f.failed()) f.number_in("link.failsafe_after_s", false, bounds::kLinkFailsafeAfterS, c.link.leader.failsafe_after_s);
  if (f.failed()) return;
  if (c.link.leader.failsafe_after_s <= c.link.leader.degraded_after_s) {
    f.fail("link.failsafe_after_s", "must be longer than link.degraded_after_s");
    return;
  }
  if (c.vessel >= c.link.vessel_count || c.link.leader_id >= c.link.vessel_count) {
    f.fail("link.vessels", "must count this vessel and the leader (ids 0 .. link.vessels - 1)");
    return;
  }
  if (c.link.transport != LinkConfig::Transport::kUdp) return;
  if (!f.has("link.bind") || !parse_endpoint(f.text("link.bind"), c.link.bind_address, c.link.port)) {
    f.fail("link.bind", f.has("link.bind") ? "expected ADDRESS:PORT, got " + cfg::quoted(f.text("link.bind")) : "");
    return;
  }
  if (f.has("link.multicast")) {
    if (!parse_endpoint(f.text("link.multicast"), c.link.multicast_group, c.link.multicast_port)) {
      f.fail("link.multicast", "expected GROUP:PORT, got " + cfg::quoted(f.text("link.multicast")));
      return;
    }
  } else if (f.has("link.peers")) {
    const std::string peers = f.text("link.peers");
    std::size_t at = 0;
    while (at <= peers.size()) {
      const std::size_t comma = std::min(peers.find(',', at), peers.size());
      std::pair<std::string, std::uint16_t> peer;
      if (!parse_endpoint(std::string_view(peers).substr(at, comma - at), peer.first, peer.second)) {
        f.fail("link.peers", "expected ADDRESS:PORT, ADDRESS:PORT, ..., got " + cfg::quoted(peers));
        return;
      }
      c.link.peers.push_back(peer);
      at = comma + 1;
    }
  } else {
    f.fail("link.peers", "link.transport = udp needs link.peers or link.multicast");
    return;
  }
  if (!f.has("link.key_file")) {
    f.fail("link.key_file", "");
    return;
  }
  c.link.key_file = f.text("link.key_file");
}

void read_estimator(cfg::KeyValueFile& f, FirmwareConfig& c) {
  read_bool(f, "estimator", c.estimator);
  for (const EstimatorKey& k : estimator_keys(c.sensors)) {
    if (f.failed()) return;
    if (f.has(k.key) && !c.estimator) {
      f.fail(k.key, "needs estimator = on");
      return;
    }
    f.number_in(k.key, false, k.range, *k.value);
  }
  std::array<bool*, 4> fitted = {&c.sensors.heading_sensor, &c.sensors.attitude_sensor, &c.sensors.rate_of_turn_sensor,
                                 &c.sensors.roll_rate_sensor};
  for (std::size_t i = 0; i < kEstimatorSensorKeys.size() && !f.failed(); ++i) read_bool(f, kEstimatorSensorKeys[i], *fitted[i]);
  if (!f.failed() && c.estimator && !c.sensors.heading_sensor && !c.sensors.attitude_sensor) {
    f.fail("estimator.heading", "the estimator needs a heading: 127250 or 127257");
  }
  // On estimated velocities the observer's default gain is lower (docs/sensing.md).
  if (!f.failed() && c.estimator && !f.has("observer.gain_scale")) {
    c.observer_gains = ctl::observer_gains_scaled(ctl::default_observer_gain_scale(c.control.variant, true));
  }
}

}  // namespace

std::optional<FirmwareConfig> parse_firmware_config(const std::string& text, const std::string& name,
                                                    std::string& error) {
  std::optional<cfg::KeyValueFile> parsed = cfg::KeyValueFile::parse(text, name, known_keys(), error);
  if (!parsed) return std::nullopt;
  cfg::KeyValueFile& f = *parsed;
  FirmwareConfig c;
  long vessel = 0;
  if (f.integer_in("vessel", true, bounds::kVessel, vessel)) c.vessel = static_cast<int>(vessel);
  if (!f.failed() && !c.is_leader()) {
    cfg::read_offset(f, "offset_m", c.offset_body_m);
  } else if (!f.failed() && f.has("offset_m")) {
    f.fail("offset_m", "the leader (vessel 0) has no formation offset");
  }
  if (!f.failed() && !c.is_leader() && f.has("reconfigure.at_s")) {
    ctl::OffsetChange change;
    f.number_in("reconfigure.at_s", true, bounds::kReconfigureAtS, change.at_s);
    if (!f.failed()) cfg::read_offset(f, "reconfigure.offset_m", change.offset_body_m);
    c.offset_change = change;
  } else if (!f.failed() && (f.has("reconfigure.at_s") || f.has("reconfigure.offset_m"))) {
    f.fail(f.has("reconfigure.at_s") ? "reconfigure.at_s" : "reconfigure.offset_m",
           c.is_leader() ? "the leader (vessel 0) has no formation offset" : "a new offset needs reconfigure.at_s");
  }
  if (!f.failed()) cfg::read_vessel_params(f, "model.", c.control.vessel);
  if (!f.failed()) cfg::read_leader_path(f, c.control.leader_path);
  std::string variant = "ours";
  if (!f.failed()) f.choice("variant", false, {"ours", "article"}, variant);
  c.control.variant = variant == "ours" ? ctl::ControllerVariant::kOurs : ctl::ControllerVariant::kArticle;
  if (!f.failed()) {
    cfg::read_controller_keys(f, c.control.q_diagonal, c.control.period_s, c.control.td_speed_factor_radps,
                              c.control.td_trigger_m, c.control.separation_m);
  }
  if (!f.failed()) read_bool(f, "observer", c.use_observer);
  double gain_scale = ctl::default_observer_gain_scale(c.control.variant);
  if (!f.failed()) f.number_in("observer.gain_scale", false, bounds::kObserverGainScale, gain_scale);
  c.observer_gains = ctl::observer_gains_scaled(gain_scale);
  if (!f.failed()) read_address(f, "can.controller_address", c.can.controller);
  if (!f.failed()) read_address(f, "can.sensor_address", c.can.sensors);
  if (!f.failed() && !c.is_leader()) {
    if (!f.has("can.leader_address")) {
      f.fail("can.leader_address", "");
    } else {
      read_address(f, "can.leader_address", c.can.leader);
    }
  }
  if (!f.failed() && c.can.controller == c.can.sensors) {
    f.fail("can.sensor_address", "must differ from can.controller_address");
  }
  if (!f.failed() && !c.is_leader() && c.can.leader == c.can.controller) {
    f.fail("can.leader_address", "must differ from can.controller_address");
  }
  struct KeyedValue {
    const char* key = nullptr;
    double* value = nullptr;
    bounds::Range range = bounds::kTimeoutS;
  };
  const std::array<KeyedValue, 6> timeouts = {{{"timeout.position_s", &c.timeouts.position_s, bounds::kTimeoutS},
                                               {"timeout.attitude_s", &c.timeouts.attitude_s, bounds::kTimeoutS},
                                               {"timeout.rate_of_turn_s", &c.timeouts.rate_of_turn_s, bounds::kTimeoutS},
                                               {"timeout.speed_s", &c.timeouts.speed_s, bounds::kTimeoutS},
                                               {"timeout.roll_rate_s", &c.timeouts.roll_rate_s, bounds::kTimeoutS},
                                               {"failsafe.hold_s", &c.failsafe_hold_s, bounds::kFailsafeHoldS}}};
  for (const KeyedValue& t : timeouts) {
    if (!f.failed()) f.number_in(t.key, false, t.range, *t.value);
  }
  if (!f.failed()) f.number_in("origin.latitude_deg", true, bounds::kLatitudeDeg, c.origin_latitude_deg);
  if (!f.failed()) f.number_in("origin.longitude_deg", true, bounds::kLongitudeDeg, c.origin_longitude_deg);
  std::string allocation = "none";
  if (!f.failed()) f.choice("allocation", false, {"none", "rudder_thruster"}, allocation);
  c.allocation.kind = allocation == "none" ? AllocationKind::kNone : AllocationKind::kRudderThruster;
  if (!f.failed()) f.number_in("allocation.max_thrust_n", false, bounds::kMaxThrustN, c.allocation.max_thrust_n);
  if (!f.failed()) {
    f.number_in("allocation.rudder_moment_nm_per_rad", false, bounds::kRudderMomentNmPerRad,
                c.allocation.rudder_moment_nm_per_rad);
  }
  if (!f.failed()) f.number_in("allocation.max_rudder_rad", false, bounds::kMaxRudderRad, c.allocation.max_rudder_rad);
  long small = 0;
  if (!f.failed() && f.integer_in("allocation.thruster_identifier", false, bounds::kActuatorInstance, small)) {
    c.allocation.thruster_identifier = static_cast<std::uint8_t>(small);
  }
  if (!f.failed() && f.integer_in("allocation.rudder_instance", false, bounds::kActuatorInstance, small)) {
    c.allocation.rudder_instance = static_cast<std::uint8_t>(small);
  }
  if (!f.failed()) read_thruster_timeout(f, c.control.period_s, c.allocation.thruster_timeout_s);
  if (!f.failed()) read_bool(f, "rt.lock_memory", c.realtime.lock_memory);
  if (!f.failed() && f.integer_in("rt.fifo_priority", false, bounds::kFifoPriority, small)) {
    c.realtime.fifo_priority = static_cast<int>(small);
  }
  if (!f.failed() && f.integer_in("rt.cpu", false, bounds::kCpu, small)) c.realtime.cpu = static_cast<int>(small);
  if (!f.failed() && f.integer_in("can.max_frames_per_cycle", false, bounds::kFramesPerCycle, small)) {
    c.max_frames_per_cycle = static_cast<int>(small);
  }
  if (!f.failed()) read_link(f, c);
  if (!f.failed()) read_estimator(f, c);
  return f.finish(std::move(c), error);
}

std::string estimator_config_text(const SensorDeclarations& declarations) {
  SensorDeclarations d = declarations;
  std::string text = "estimator = on\n";
  for (const EstimatorKey& k : estimator_keys(d)) text += k.key + " = " + cfg::exact_text(*k.value) + "\n";
  const std::array<bool, 4> fitted = {d.heading_sensor, d.attitude_sensor, d.rate_of_turn_sensor, d.roll_rate_sensor};
  for (std::size_t i = 0; i < kEstimatorSensorKeys.size(); ++i) {
    text += std::string(kEstimatorSensorKeys[i]) + " = " + (fitted[i] ? "on" : "off") + "\n";
  }
  return text;
}

std::optional<FirmwareConfig> load_firmware_config(const std::string& path, std::string& error) {
  std::string text;
  if (!cfg::read_text_file(path, text, error)) return std::nullopt;
  return parse_firmware_config(text, path, error);
}

}  // namespace usv::fw
