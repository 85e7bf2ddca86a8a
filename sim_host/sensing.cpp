#include "sensing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <vector>

#include "key_value_file.hpp"

namespace usv::sim {

namespace {

/// The defaults of plant::SensorProfile: RTK fixed at a u-blox F9 class receiver's datasheet
/// accuracy, 0.01 m CEP (0.0085 m per axis: half white, half wandering), 0.05 m/s velocity.
plant::SensorProfile rtk_profile() { return plant::SensorProfile{}; }

/// An SBAS / single-band receiver (docs/sensing.md): about 1 m per axis, wandering over minutes;
/// no second antenna, so the heading is the AHRS's magnetic one, corrected.
plant::SensorProfile sbas_profile() {
  plant::SensorProfile p;
  p.gnss_position = {5.0, 0.08, 0.3};
  p.gnss_wander_sigma_m = 0.9;
  p.gnss_wander_time_s = 120.0;
  p.gnss_method = 2;
  p.gnss_velocity = {5.0, 0.08, 0.1};
  p.heading = {10.0, 0.02, 1.5 * plant::kDegToRad};
  p.position_sigma_limit_m = 3.0;
  return p;
}

/// One number of a profile file: its key, where it goes, its bounds and the factor from the
/// file's unit to the profile's.
struct NumberKey {
  std::string key;
  double* value;
  bounds::Range range;
  double scale = 1.0;
};

constexpr bounds::Range kSigmaMps{0.0, 10.0};
constexpr bounds::Range kSigmaDeg{0.0, 30.0};
constexpr bounds::Range kSigmaDegps{0.0, 10.0};
constexpr bounds::Range kDropout{0.0, 1.0, false, true};

struct StreamKeys {
  std::string name;
  plant::SensorStreamProfile* stream;
  std::string sigma_key;  ///< "" for the gyros (their sigma is the density's)
  bounds::Range sigma_range;
  double sigma_scale;
};

std::vector<StreamKeys> stream_keys(plant::SensorProfile& p) {
  return {{"gnss_position", &p.gnss_position, "sigma_m", bounds::kGnssSigmaM, 1.0},
          {"gnss_velocity", &p.gnss_velocity, "sigma_mps", kSigmaMps, 1.0},
          {"heading", &p.heading, "sigma_deg", kSigmaDeg, plant::kDegToRad},
          {"attitude", &p.attitude, "roll_sigma_deg", kSigmaDeg, plant::kDegToRad},
          {"rate_of_turn", &p.rate_of_turn, "", kSigmaDeg, 1.0},
          {"roll_rate", &p.roll_rate, "", kSigmaDeg, 1.0},
          {"water_speed", &p.water_speed, "sigma_mps", kSigmaMps, 1.0},
          {"speed_log", &p.speed_log, "sigma_mps", kSigmaMps, 1.0}};
}

std::vector<NumberKey> number_keys(plant::SensorProfile& p) {
  std::vector<NumberKey> keys;
  for (const StreamKeys& s : stream_keys(p)) {
    keys.push_back({s.name + ".rate_hz", &s.stream->rate_hz, bounds::kSensorRateHz});
    keys.push_back({s.name + ".latency_s", &s.stream->latency_s, bounds::kSensorLatencyS});
    keys.push_back({s.name + ".dropout", &s.stream->dropout_fraction, kDropout});
    if (!s.sigma_key.empty()) keys.push_back({s.name + "." + s.sigma_key, &s.stream->sigma, s.sigma_range, s.sigma_scale});
  }
  keys.push_back({"gnss_position.wander_sigma_m", &p.gnss_wander_sigma_m, bounds::kGnssSigmaM});
  keys.push_back({"gnss_position.wander_time_s", &p.gnss_wander_time_s, bounds::kGnssWanderTimeS});
  keys.push_back({"attitude.yaw_sigma_deg", &p.attitude_yaw_sigma_rad, kSigmaDeg, plant::kDegToRad});
  keys.push_back({"gyro.density_degps_rthz", &p.gyro_density_radps_rthz, kSigmaDegps, plant::kDegToRad});
  keys.push_back({"gyro.bias_sigma_degps", &p.gyro_bias_sigma_radps, kSigmaDegps, plant::kDegToRad});
  keys.push_back({"gyro.bias_walk_rad2ps3", &p.gyro_bias_walk_psd_rad2ps3, bounds::kGyroBiasWalk});
  keys.push_back({"estimator.position_sigma_limit_m", &p.position_sigma_limit_m, bounds::kPositionSigmaLimitM});
  return keys;
}

/// 129029's method field by name (canboat's GNSS_METHOD lookup).
const std::array<std::pair<const char*, std::uint8_t>, 4> kMethods = {
    {{"gnss", 1}, {"dgnss", 2}, {"rtk_fixed", 4}, {"rtk_float", 5}}};

}  // namespace

std::optional<plant::SensorProfile> shipped_profile(const std::string& name) {
  if (name == "rtk") return rtk_profile();
  if (name == "sbas") return sbas_profile();
  return std::nullopt;
}

bool sensing_profile(const std::string& name_or_path, std::optional<plant::SensorProfile>& out, std::string& error) {
  out.reset();
  if (name_or_path == "ideal") return true;
  if (auto p = shipped_profile(name_or_path)) {
    out = *p;
    return true;
  }
  // Not a shipped name: a profile file. A name without a path separator or '.' is a typo.
  if (name_or_path.find('/') == std::string::npos && name_or_path.find('.') == std::string::npos) {
    error = "--sensors: unknown profile " + cfg::quoted(name_or_path) + " (expected ideal, rtk, sbas or a profile file)";
    return false;
  }
  plant::SensorProfile profile;
  std::set<std::string> known = {"base", "gnss_position.method"};
  for (const NumberKey& k : number_keys(profile)) known.insert(k.key);
  for (const StreamKeys& s : stream_keys(profile)) known.insert(s.name + ".enabled");
  std::optional<cfg::KeyValueFile> file = cfg::KeyValueFile::load(name_or_path, known, error);
  if (!file) {
    error = "--sensors: " + error;
    return false;
  }
  std::string base = "rtk";
  file->choice("base", false, {"rtk", "sbas"}, base);
  profile = *shipped_profile(base);
  for (const NumberKey& k : number_keys(profile)) {
    double v = 0.0;
    if (file->has(k.key) && file->number_in(k.key, false, k.range, v)) *k.value = v * k.scale;
  }
  for (const StreamKeys& s : stream_keys(profile)) {
    std::string on;
    if (file->has(s.name + ".enabled") && file->choice(s.name + ".enabled", false, {"true", "false"}, on)) {
      s.stream->enabled = on == "true";
    }
  }
  std::string method;
  if (file->has("gnss_position.method") &&
      file->choice("gnss_position.method", false, {"gnss", "dgnss", "rtk_fixed", "rtk_float"}, method)) {
    for (const auto& [word, value] : kMethods) {
      if (method == word) profile.gnss_method = value;
    }
  }
  if (!file->failed() && !profile.gnss_position.enabled) {
    file->fail("gnss_position.enabled", "the estimator needs a position: the GNSS cannot be disabled");
  }
  if (!file->failed() && !profile.heading.enabled && !profile.attitude.enabled) {
    file->fail("heading.enabled", "the estimator needs a heading: 127250 or 127257");
  }
  std::optional<plant::SensorProfile> done = file->finish(profile, error);
  if (!done) {
    error = "--sensors: " + error;
    return false;
  }
  out = *done;
  return true;
}

fw::SensorDeclarations declarations_for(const plant::SensorProfile& p) {
  fw::SensorDeclarations d;
  // The fixes' white part; their wander is declared as such (the estimator's consider states).
  d.position_sigma_by_method_m[p.gnss_method & 0x0F] = std::max(p.gnss_position.sigma, 1e-3);
  d.gnss_wander_sigma_m = p.gnss_wander_sigma_m;
  d.gnss_wander_time_s = p.gnss_wander_time_s;
  // Before the first 129029 (at most 1 s): as declared for its fix type too.
  d.position_rapid_sigma_m = d.position_sigma_by_method_m[p.gnss_method & 0x0F];
  d.gnss_latency_s = p.gnss_position.latency_s;
  d.velocity_sigma_mps = std::max(p.gnss_velocity.sigma, 1e-3);
  d.heading_latency_s = p.heading.latency_s;
  d.heading_sigma_rad = std::max(p.heading.sigma, 1e-4);
  d.attitude_latency_s = p.attitude.latency_s;
  d.roll_sigma_rad = std::max(p.attitude.sigma, 1e-4);
  d.attitude_yaw_sigma_rad = std::max(p.attitude_yaw_sigma_rad, 1e-4);
  d.rate_of_turn_latency_s = p.rate_of_turn.latency_s;
  d.rate_of_turn_sigma_radps = std::max(p.gyro_density_radps_rthz * std::sqrt(p.rate_of_turn.rate_hz), 1e-5);
  d.roll_rate_latency_s = p.roll_rate.latency_s;
  d.roll_rate_sigma_radps = std::max(p.gyro_density_radps_rthz * std::sqrt(p.roll_rate.rate_hz), 1e-5);
  d.water_speed_latency_s = p.water_speed.latency_s;
  d.water_speed_sigma_mps = std::max(p.water_speed.sigma, 1e-3);
  d.log_latency_s = p.speed_log.latency_s;
  d.log_sigma_mps = std::max(p.speed_log.sigma, 1e-3);
  d.gnss_rate_hz = p.gnss_position.rate_hz;
  d.gyro_bias_sigma_radps = std::max(p.gyro_bias_sigma_radps, 1e-4);
  d.gyro_bias_walk_psd_rad2ps3 = std::max(p.gyro_bias_walk_psd_rad2ps3, 1e-12);
  d.position_sigma_limit_m = p.position_sigma_limit_m;
  d.heading_sensor = p.heading.enabled;
  d.attitude_sensor = p.attitude.enabled;
  d.rate_of_turn_sensor = p.rate_of_turn.enabled;
  d.roll_rate_sensor = p.roll_rate.enabled;
  return d;
}

est::EkfSettings ekf_settings_for(const plant::SensorProfile& p, double period_s) {
  return fw::ekf_settings(declarations_for(p), period_s);
}

std::string estimator_counters_json(const est::VesselEkf& ekf) {
  char buf[320];
  std::uint32_t fused = 0, rejected = 0, resets = 0, refused = 0;
  std::string kinds;
  for (int m = 0; m < est::kMeasurementKindCount; ++m) {
    const auto kind = static_cast<est::MeasurementKind>(m);
    const est::KindCounters& kc = ekf.counters(kind);
    fused += kc.fused;
    rejected += kc.rejected_by_gate;
    resets += kc.resets;
    refused += kc.refused_invalid + kc.refused_too_old + kc.refused_future + kc.refused_buffer_full;
    if (kc.fused + kc.rejected_by_gate + kc.resets == 0) continue;
    std::snprintf(buf, sizeof buf, "%s\"%s\": {\"fused\": %u, \"rejected\": %u, \"resets\": %u, \"mean_nis\": %.4g}",
                  kinds.empty() ? "" : ", ", est::kind_name(kind), kc.fused, kc.rejected_by_gate, kc.resets,
                  kc.fused > 0 ? kc.nis_sum / kc.fused : 0.0);
    kinds += buf;
  }
  const est::FilterCounters& fc = ekf.filter_counters();
  std::snprintf(buf, sizeof buf,
                "\"fused\": %u, \"rejected_by_gate\": %u, \"resets\": %u, \"refused\": %u, \"initializations\": %u, "
                "\"divergence_resets\": %u, ",
                fused, rejected, resets, refused, fc.initializations, fc.divergence_resets);
  return buf + std::string("\"by_kind\": {") + kinds + "}";
}

VesselSensing::VesselSensing(const SensingOptions& options, int vessel)
    : model_(options.profile, options.seed, vessel), decoder_(declarations_for(options.profile), kSimulationOrigin) {
  model_.set_gnss_outage(options.gnss_outage_start_s, options.gnss_outage_end_s);
}

void VesselSensing::collect(double now_s) {
  plant::SensorSample sample;
  std::array<hal::CanFrame, plant::kMaxSampleFrames> frames{};
  while (model_.pop_received(now_s, sample)) {
    const int n = plant::sensor_sample_frames(sample, kSimulationOrigin, 0x10, sid_, fast_sequence_, frames,
                                              encode_failures_);
    sid_ = static_cast<std::uint8_t>((sid_ + 1) % 250);
    fast_sequence_ = static_cast<std::uint8_t>((fast_sequence_ + 1) & 7);
    for (int i = 0; i < n; ++i) {
      if (pending_count_ == kFrameCapacity) {
        ++frames_lost_;
        continue;
      }
      frames_pending_[static_cast<std::size_t>(pending_count_++)] = {frames[static_cast<std::size_t>(i)], sample.received_s};
    }
  }
}

void VesselSensing::decode_into(ctl::VesselController& controller) {
  fw::SensorFrameDecoder::Measurements measurements{};
  for (int i = 0; i < pending_count_; ++i) {
    const PendingFrame& p = frames_pending_[static_cast<std::size_t>(i)];
    ++frames_;
    int count = 0;
    const auto rx_ns = static_cast<std::int64_t>(std::llround(p.received_s * 1e9));
    const fw::SensorFrameResult r = decoder_.decode(p.frame, rx_ns, p.received_s, measurements, count);
    if (r == fw::SensorFrameResult::kDecodeError) ++decode_errors_;
    for (int k = 0; k < count; ++k) {
      if (controller.push_measurement(measurements[static_cast<std::size_t>(k)]) != est::PushStatus::kAccepted) {
        ++pushes_refused_;
      }
    }
  }
  pending_count_ = 0;
}

}  // namespace usv::sim
