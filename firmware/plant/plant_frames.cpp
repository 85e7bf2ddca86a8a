#include "plant_frames.hpp"

#include <cmath>

#include "can/geodetic.hpp"
#include "can/pgn.hpp"
#include "common/angles.hpp"

namespace usv::fw {

namespace {
can::Identifier id_of(std::uint32_t pgn, std::uint8_t source) {
  can::Identifier id;
  id.priority = can::default_priority(pgn);
  id.pgn = pgn;
  id.source = source;
  return id;
}
}  // namespace

SensorValues sensor_values(const State& chi, double origin_latitude_deg, double origin_longitude_deg) {
  SensorValues v;
  can::local_to_geodetic(can::GeoOrigin{origin_latitude_deg, origin_longitude_deg}, chi[kX], chi[kY], v.latitude_deg,
                         v.longitude_deg);
  v.yaw_rad = wrap_angle_rad(chi[kPsi]);
  v.roll_rad = chi[kPhi];
  v.rate_of_turn_radps = chi[kR] * std::cos(chi[kPhi]);  // heading rate psi' (docs/can.md)
  v.roll_rate_radps = chi[kP];
  // The simulated current acts as a force, so water- and ground-referenced speeds coincide.
  v.surge_mps = chi[kU];
  v.sway_mps = chi[kV];
  return v;
}

int sensor_frames(const SensorValues& values, std::uint8_t source, std::uint8_t sid, const SensorSelection& select,
                  std::uint8_t fast_sequence, SensorFrames& out, int& encode_failures) {
  int n = 0;
  const auto next = [&]() -> hal::CanFrame& { return out[static_cast<std::size_t>(n)]; };
  if (select.position) {
    can::PositionRapid m;
    if (!select.not_available) {
      m.latitude_deg = values.latitude_deg;
      m.longitude_deg = values.longitude_deg;
    }
    if (can::encode(m, id_of(can::kPgnPositionRapid, source), next()) == can::CodecStatus::kOk) { ++n; } else { ++encode_failures; }
  }
  if (select.attitude) {
    can::Attitude m;
    m.sid = sid;
    if (!select.not_available) {
      m.yaw_rad = values.yaw_rad;
      m.roll_rad = values.roll_rad;
    }
    if (can::encode(m, id_of(can::kPgnAttitude, source), next()) == can::CodecStatus::kOk) { ++n; } else { ++encode_failures; }
  }
  if (select.rate_of_turn) {
    can::RateOfTurn m;
    m.sid = sid;
    m.rate_radps = values.rate_of_turn_radps;
    if (can::encode(m, id_of(can::kPgnRateOfTurn, source), next()) == can::CodecStatus::kOk) { ++n; } else { ++encode_failures; }
  }
  if (select.roll_rate) {
    can::RollRate m;
    m.sid = sid;
    m.roll_rate_radps = values.roll_rate_radps;
    if (can::encode(m, id_of(can::kPgnRollRate, source), next()) == can::CodecStatus::kOk) { ++n; } else { ++encode_failures; }
  }
  if (select.speed) {
    can::SpeedComponents m;
    m.water_longitudinal_mps = values.surge_mps;
    m.water_transverse_mps = values.sway_mps;
    m.ground_longitudinal_mps = values.surge_mps;
    m.ground_transverse_mps = values.sway_mps;
    can::FastPacketFrames frames;
    if (can::encode(m, id_of(can::kPgnSpeedComponents, source), fast_sequence, frames) == can::CodecStatus::kOk) {
      for (int i = 0; i < frames.count && n < kMaxSensorFrames; ++i) out[static_cast<std::size_t>(n++)] = frames.frames[static_cast<std::size_t>(i)];
    } else {
      ++encode_failures;
    }
  }
  return n;
}

}  // namespace usv::fw
