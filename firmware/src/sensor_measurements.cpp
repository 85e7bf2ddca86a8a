#include "sensor_measurements.hpp"

#include <algorithm>
#include <cmath>

#include "can/pgn.hpp"

namespace usv::fw {

namespace {
using est::MeasurementKind;

est::Measurement measurement(MeasurementKind kind, double time_s, double value, double sigma) {
  est::Measurement m;
  m.kind = kind;
  m.time_s = time_s;
  m.value = value;
  m.variance = sigma * sigma;
  return m;
}

template <class Msg>
bool decoded(const std::uint8_t* payload, std::size_t length, Msg& msg) {
  return can::decode(payload, length, msg) == can::CodecStatus::kOk;
}
}  // namespace

est::EkfSettings ekf_settings(const SensorDeclarations& d, double period_s) {
  est::EkfSettings s;
  double latency_s = d.gnss_latency_s;
  if (d.heading_sensor) latency_s = std::max(latency_s, d.heading_latency_s);
  if (d.attitude_sensor) latency_s = std::max(latency_s, d.attitude_latency_s);
  if (d.rate_of_turn_sensor) latency_s = std::max(latency_s, d.rate_of_turn_latency_s);
  if (d.roll_rate_sensor) latency_s = std::max(latency_s, d.roll_rate_latency_s);
  // 20 ms beyond the slowest latency: a frame stamped on receive a little late is still fused.
  s.fusion_delay_s = std::max(s.fusion_delay_s, latency_s + 0.02);
  s.max_step_s = std::max(s.max_step_s, 2.0 * period_s);
  s.cog_velocity_sigma_mps = d.velocity_sigma_mps;
  s.position_sigma_limit_m = d.position_sigma_limit_m;
  s.initial.gyro_bias_radps = d.gyro_bias_sigma_radps;
  s.process_noise.roll_gyro_bias_psd_rad2ps3 = d.gyro_bias_walk_psd_rad2ps3;
  s.process_noise.yaw_gyro_bias_psd_rad2ps3 = d.gyro_bias_walk_psd_rad2ps3;
  s.process_noise.gnss_wander_sigma_m = d.gnss_wander_sigma_m;
  s.process_noise.gnss_wander_time_s = d.gnss_wander_time_s;
  s.dead_reckoning_after_s = std::max(s.dead_reckoning_after_s, 5.0 / d.gnss_rate_hz);
  if (!d.heading_sensor) {
    s.sensor(est::MeasurementKind::kHeading).required = false;
    s.sensor(est::MeasurementKind::kAttitudeYaw).required = true;
  }
  if (!d.attitude_sensor) s.sensor(est::MeasurementKind::kAttitudeRoll).required = false;
  if (!d.rate_of_turn_sensor) s.sensor(est::MeasurementKind::kRateOfTurn).required = false;
  if (!d.roll_rate_sensor) s.sensor(est::MeasurementKind::kRollRate).required = false;
  return s;
}

SensorFrameResult SensorFrameDecoder::decode(const hal::CanFrame& frame, std::int64_t rx_ns, double rx_s,
                                             Measurements& out, int& count) {
  count = 0;
  const can::Identifier id = can::unpack_identifier(frame.id);
  if (can::is_fast_packet(id.pgn)) {
    can::FastPacketReassembler::Completed done{};
    const can::CodecStatus st = reassembler_.push(frame, rx_ns, done);
    if (st == can::CodecStatus::kIncomplete) return SensorFrameResult::kIncomplete;
    if (st != can::CodecStatus::kOk) return SensorFrameResult::kDecodeError;
    return decode_message(done.pgn, done.payload, done.length, rx_s, out, count);
  }
  return decode_message(id.pgn, frame.data.data(), frame.length, rx_s, out, count);
}

SensorFrameResult SensorFrameDecoder::decode_message(std::uint32_t pgn, const std::uint8_t* payload,
                                                     std::size_t length, double rx_s, Measurements& out,
                                                     int& count) {
  count = 0;
  const SensorDeclarations& d = declarations_;
  const auto position = [&](double lat, double lon, double latency_s, double sigma) {
    double x = 0.0;
    double y = 0.0;
    can::geodetic_to_local(origin_, lat, lon, x, y);
    out[0] = measurement(MeasurementKind::kPositionNorth, rx_s - latency_s, x, sigma);
    out[1] = measurement(MeasurementKind::kPositionEast, rx_s - latency_s, y, sigma);
    count = 2;
  };
  switch (pgn) {
    case can::kPgnGnssPositionData: {
      can::GnssPositionData m;
      if (!decoded(payload, length, m)) return SensorFrameResult::kDecodeError;
      method_ = static_cast<std::uint8_t>(static_cast<std::uint8_t>(m.method) & 0x0Fu);
      method_rx_s_ = rx_s;
      const double sigma = d.position_sigma_by_method_m[method_];
      if (!m.latitude_deg || !m.longitude_deg || !(sigma > 0.0)) return SensorFrameResult::kNotAvailable;
      position(*m.latitude_deg, *m.longitude_deg, d.gnss_latency_s, sigma);
      return SensorFrameResult::kMeasurements;
    }
    case can::kPgnPositionRapid: {
      can::PositionRapid m;
      if (!decoded(payload, length, m)) return SensorFrameResult::kDecodeError;
      // The fix a 129029 has just given (the precise one), or one whose 129029 was lost.
      if (std::abs(rx_s - method_rx_s_) <= kSameFixS) return SensorFrameResult::kDuplicate;
      // The fix type of the latest 129029: no fix, no position; none lately, the declared default.
      const bool typed = rx_s - method_rx_s_ <= kFixTypeTimeoutS;
      const double sigma = typed ? d.position_sigma_by_method_m[method_] : d.position_rapid_sigma_m;
      if (!m.latitude_deg || !m.longitude_deg || !(sigma > 0.0)) return SensorFrameResult::kNotAvailable;
      position(*m.latitude_deg, *m.longitude_deg, d.gnss_latency_s, sigma);
      return SensorFrameResult::kMeasurements;
    }
    case can::kPgnCogSogRapid: {
      can::CogSogRapid m;
      if (!decoded(payload, length, m)) return SensorFrameResult::kDecodeError;
      if (m.sog_mps) out[count++] = measurement(MeasurementKind::kSpeedOverGround, rx_s - d.gnss_latency_s, *m.sog_mps, d.velocity_sigma_mps);
      if (m.cog_rad) out[count++] = measurement(MeasurementKind::kCourseOverGround, rx_s - d.gnss_latency_s, *m.cog_rad, d.cog_floor_rad);
      return count > 0 ? SensorFrameResult::kMeasurements : SensorFrameResult::kNotAvailable;
    }
    case can::kPgnVesselHeading: {
      can::VesselHeading m;
      if (!decoded(payload, length, m)) return SensorFrameResult::kDecodeError;
      // A magnetic heading needs the deviation and variation applied; ours are true (dual antenna).
      if (!m.heading_rad || m.reference != can::kHeadingReferenceTrue) return SensorFrameResult::kNotAvailable;
      out[count++] = measurement(MeasurementKind::kHeading, rx_s - d.heading_latency_s, *m.heading_rad, d.heading_sigma_rad);
      return SensorFrameResult::kMeasurements;
    }
    case can::kPgnAttitude: {
      can::Attitude m;
      if (!decoded(payload, length, m)) return SensorFrameResult::kDecodeError;
      if (m.roll_rad) out[count++] = measurement(MeasurementKind::kAttitudeRoll, rx_s - d.attitude_latency_s, *m.roll_rad, d.roll_sigma_rad);
      if (m.yaw_rad) out[count++] = measurement(MeasurementKind::kAttitudeYaw, rx_s - d.attitude_latency_s, *m.yaw_rad, d.attitude_yaw_sigma_rad);
      return count > 0 ? SensorFrameResult::kMeasurements : SensorFrameResult::kNotAvailable;
    }
    case can::kPgnRateOfTurn: {
      can::RateOfTurn m;
      if (!decoded(payload, length, m)) return SensorFrameResult::kDecodeError;
      if (!m.rate_radps) return SensorFrameResult::kNotAvailable;
      out[count++] = measurement(MeasurementKind::kRateOfTurn, rx_s - d.rate_of_turn_latency_s, *m.rate_radps, d.rate_of_turn_sigma_radps);
      return SensorFrameResult::kMeasurements;
    }
    case can::kPgnRollRate: {
      can::RollRate m;
      if (!decoded(payload, length, m)) return SensorFrameResult::kDecodeError;
      if (!m.roll_rate_radps) return SensorFrameResult::kNotAvailable;
      out[count++] = measurement(MeasurementKind::kRollRate, rx_s - d.roll_rate_latency_s, *m.roll_rate_radps, d.roll_rate_sigma_radps);
      return SensorFrameResult::kMeasurements;
    }
    case can::kPgnSpeedWater: {
      can::Speed m;
      if (!decoded(payload, length, m)) return SensorFrameResult::kDecodeError;
      if (!m.water_mps) return SensorFrameResult::kNotAvailable;
      out[count++] = measurement(MeasurementKind::kSpeedThroughWater, rx_s - d.water_speed_latency_s, *m.water_mps, d.water_speed_sigma_mps);
      return SensorFrameResult::kMeasurements;
    }
    case can::kPgnSpeedComponents: {
      can::SpeedComponents m;
      if (!decoded(payload, length, m)) return SensorFrameResult::kDecodeError;
      if (m.water_longitudinal_mps) out[count++] = measurement(MeasurementKind::kLogSurge, rx_s - d.log_latency_s, *m.water_longitudinal_mps, d.log_sigma_mps);
      if (m.water_transverse_mps) out[count++] = measurement(MeasurementKind::kLogSway, rx_s - d.log_latency_s, *m.water_transverse_mps, d.log_sigma_mps);
      return count > 0 ? SensorFrameResult::kMeasurements : SensorFrameResult::kNotAvailable;
    }
    default:
      return SensorFrameResult::kNotSensor;
  }
}

}  // namespace usv::fw
