#include "sensor_model.hpp"

#include <cmath>

#include "can/pgn.hpp"
#include "common/angles.hpp"
#include "model/vessel_model.hpp"

namespace usv::plant {

namespace {
constexpr double kTwoPi = 2.0 * 3.14159265358979323846;

can::Identifier id_of(std::uint32_t pgn, std::uint8_t source) {
  can::Identifier id;
  id.priority = can::default_priority(pgn);
  id.pgn = pgn;
  id.source = source;
  return id;
}

/// [0, 2 pi): how 127250 and 129026 carry an angle.
double positive_angle_rad(double a) {
  const double w = std::fmod(a, kTwoPi);
  return w < 0.0 ? w + kTwoPi : w;
}
}  // namespace

SensorModel::SensorModel(const SensorProfile& profile, std::uint64_t seed, int vessel)
    : profile_(profile), rng_(seed * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(vessel) + 1) {
  const std::array<const SensorStreamProfile*, kStreams> p = {
      &profile_.gnss_position, &profile_.gnss_velocity, &profile_.heading,  &profile_.attitude,
      &profile_.rate_of_turn,  &profile_.roll_rate,     &profile_.water_speed, &profile_.speed_log};
  for (int i = 0; i < kStreams; ++i) {
    Stream& s = streams_[static_cast<std::size_t>(i)];
    s.profile = p[static_cast<std::size_t>(i)];
    // Independent devices are not in phase: a fixed phase per stream and vessel, inside a period.
    const double period_s = 1.0 / s.profile->rate_hz;
    s.next_s = period_s * std::fmod(0.137 * (i + 1) + 0.291 * vessel, 1.0);
  }
  bias_radps_ << noise(profile_.gyro_bias_sigma_radps), noise(profile_.gyro_bias_sigma_radps);
  wander_m_ << noise(profile_.gnss_wander_sigma_m), noise(profile_.gnss_wander_sigma_m);
}

bool SensorModel::due(Stream& s, double t_s) {
  if (!s.profile->enabled || t_s + 1e-9 < s.next_s) return false;
  const double period_s = 1.0 / s.profile->rate_hz;
  // One sample however many periods a long substep passed over: a sensor reports its latest value.
  s.next_s += period_s * std::floor((t_s + 1e-9 - s.next_s) / period_s + 1.0);
  if (s.profile->dropout_fraction > 0.0 && uniform_(rng_) < s.profile->dropout_fraction) {
    ++dropped_;
    return false;
  }
  return true;
}

void SensorModel::queue(SensorMessage message, const Stream& s, double t_s, double a, double b) {
  Queued q;
  q.sample.message = message;
  q.sample.measured_s = t_s;
  q.sample.received_s = t_s + s.profile->latency_s;
  q.sample.a = a;
  q.sample.b = b;
  q.sample.method = profile_.gnss_method;
  q.time_s = q.sample.received_s;
  if (!queue_.insert(q)) ++overflows_;
}

void SensorModel::observe(double t_s, const State& chi) {
  const double dt_s = observed_ ? t_s - last_s_ : 0.0;
  observed_ = true;
  last_s_ = t_s;
  if (dt_s > 0.0) {
    bias_radps_[0] += std::sqrt(profile_.gyro_bias_walk_psd_rad2ps3 * dt_s) * normal_(rng_);
    bias_radps_[1] += std::sqrt(profile_.gyro_bias_walk_psd_rad2ps3 * dt_s) * normal_(rng_);
    // Gauss-Markov, discretized exactly: the SBAS error wanders over minutes.
    const double decay = std::exp(-dt_s / profile_.gnss_wander_time_s);
    const double keep = profile_.gnss_wander_sigma_m * std::sqrt(1.0 - decay * decay);
    wander_m_[0] = decay * wander_m_[0] + keep * normal_(rng_);
    wander_m_[1] = decay * wander_m_[1] + keep * normal_(rng_);
  }
  const bool gnss = !(t_s >= outage_start_s_ && t_s < outage_end_s_);
  Stream& pos = streams_[kPos];
  if (due(pos, t_s) && gnss) {
    const double sigma = pos.profile->sigma;
    const double x = chi[kX] + wander_m_[0] + noise(sigma);
    const double y = chi[kY] + wander_m_[1] + noise(sigma);
    // 129029 first: the decoder fuses it and takes the 129025 of the same fix as a duplicate.
    if (t_s + 1e-9 >= next_position_data_s_) {
      queue(SensorMessage::kGnssPosition, pos, t_s, x, y);
      next_position_data_s_ = t_s + 1.0 / profile_.gnss_position_data_rate_hz - 1e-6;
    }
    queue(SensorMessage::kPositionRapid, pos, t_s, x, y);
  }
  Stream& vel = streams_[kVel];
  if (due(vel, t_s) && gnss) {
    const Eigen::Vector2d v =
        earth_velocity_mps(chi) + Eigen::Vector2d(noise(vel.profile->sigma), noise(vel.profile->sigma));
    queue(SensorMessage::kCogSog, vel, t_s, positive_angle_rad(std::atan2(v.y(), v.x())), v.norm());
  }
  Stream& hdg = streams_[kHdg];
  if (due(hdg, t_s)) {
    queue(SensorMessage::kHeading, hdg, t_s, positive_angle_rad(chi[kPsi] + noise(hdg.profile->sigma)), 0.0);
  }
  Stream& att = streams_[kAtt];
  if (due(att, t_s)) {
    queue(SensorMessage::kAttitude, att, t_s, wrap_angle_rad(chi[kPsi] + noise(profile_.attitude_yaw_sigma_rad)),
          chi[kPhi] + noise(att.profile->sigma));
  }
  const auto gyro_sigma = [this](const Stream& s) { return profile_.gyro_density_radps_rthz * std::sqrt(s.profile->rate_hz); };
  Stream& rot = streams_[kRot];
  if (due(rot, t_s)) {
    // 127251 carries the heading rate psi' = r cos(phi) (docs/can.md), with the gyro's bias.
    queue(SensorMessage::kRateOfTurn, rot, t_s, chi[kR] * std::cos(chi[kPhi]) + bias_radps_[1] + noise(gyro_sigma(rot)),
          0.0);
  }
  Stream& roll = streams_[kRoll];
  if (due(roll, t_s)) {
    queue(SensorMessage::kRollRate, roll, t_s, chi[kP] + bias_radps_[0] + noise(gyro_sigma(roll)), 0.0);
  }
  Stream& water = streams_[kWater];
  if (due(water, t_s)) {
    queue(SensorMessage::kWaterSpeed, water, t_s, std::max(0.0, chi[kU] + noise(water.profile->sigma)), 0.0);
  }
  Stream& log = streams_[kLog];
  if (due(log, t_s)) {
    queue(SensorMessage::kSpeedLog, log, t_s, chi[kU] + noise(log.profile->sigma), chi[kV] + noise(log.profile->sigma));
  }
}

bool SensorModel::pop_received(double now_s, SensorSample& out) {
  if (queue_.empty() || queue_.front().time_s > now_s + 1e-9) return false;
  out = queue_.front().sample;
  queue_.pop_front();
  return true;
}

int sensor_sample_frames(const SensorSample& sample, const can::GeoOrigin& origin, std::uint8_t source,
                         std::uint8_t sid, std::uint8_t fast_sequence,
                         std::array<hal::CanFrame, kMaxSampleFrames>& out, int& encode_failures) {
  can::CodecStatus st = can::CodecStatus::kOk;
  int n = 1;
  can::FastPacketFrames fast;
  bool is_fast = false;
  switch (sample.message) {
    case SensorMessage::kGnssPosition: {
      can::GnssPositionData m;
      m.sid = sid;
      double lat = 0.0;
      double lon = 0.0;
      can::local_to_geodetic(origin, sample.a, sample.b, lat, lon);
      m.latitude_deg = lat;
      m.longitude_deg = lon;
      m.method = static_cast<can::GnssMethod>(sample.method);
      st = can::encode(m, id_of(can::kPgnGnssPositionData, source), fast_sequence, fast);
      is_fast = true;
      break;
    }
    case SensorMessage::kPositionRapid: {
      can::PositionRapid m;
      double lat = 0.0;
      double lon = 0.0;
      can::local_to_geodetic(origin, sample.a, sample.b, lat, lon);
      m.latitude_deg = lat;
      m.longitude_deg = lon;
      st = can::encode(m, id_of(can::kPgnPositionRapid, source), out[0]);
      break;
    }
    case SensorMessage::kCogSog: {
      can::CogSogRapid m;
      m.sid = sid;
      m.cog_rad = sample.a;
      m.sog_mps = sample.b;
      st = can::encode(m, id_of(can::kPgnCogSogRapid, source), out[0]);
      break;
    }
    case SensorMessage::kHeading: {
      can::VesselHeading m;
      m.sid = sid;
      m.heading_rad = sample.a;
      st = can::encode(m, id_of(can::kPgnVesselHeading, source), out[0]);
      break;
    }
    case SensorMessage::kAttitude: {
      can::Attitude m;
      m.sid = sid;
      m.yaw_rad = sample.a;
      m.roll_rad = sample.b;
      st = can::encode(m, id_of(can::kPgnAttitude, source), out[0]);
      break;
    }
    case SensorMessage::kRateOfTurn: {
      can::RateOfTurn m;
      m.sid = sid;
      m.rate_radps = sample.a;
      st = can::encode(m, id_of(can::kPgnRateOfTurn, source), out[0]);
      break;
    }
    case SensorMessage::kRollRate: {
      can::RollRate m;
      m.sid = sid;
      m.roll_rate_radps = sample.a;
      st = can::encode(m, id_of(can::kPgnRollRate, source), out[0]);
      break;
    }
    case SensorMessage::kWaterSpeed: {
      can::Speed m;
      m.sid = sid;
      m.water_mps = sample.a;
      st = can::encode(m, id_of(can::kPgnSpeedWater, source), out[0]);
      break;
    }
    case SensorMessage::kSpeedLog: {
      can::SpeedComponents m;
      m.water_longitudinal_mps = sample.a;
      m.water_transverse_mps = sample.b;
      st = can::encode(m, id_of(can::kPgnSpeedComponents, source), fast_sequence, fast);
      is_fast = true;
      break;
    }
  }
  if (st != can::CodecStatus::kOk) {
    ++encode_failures;
    return 0;
  }
  if (is_fast) {
    n = 0;
    for (int i = 0; i < fast.count && n < kMaxSampleFrames; ++i) out[static_cast<std::size_t>(n++)] = fast.frames[static_cast<std::size_t>(i)];
  }
  return n;
}

}  // namespace usv::plant
