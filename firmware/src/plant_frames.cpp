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

int sensor_frames(const State& chi, std::uint8_t source, std::uint8_t sid, double origin_latitude_deg,
                  double origin_longitude_deg, const SensorSelection& select, std::uint8_t fast_sequence,
                  SensorFrames& out, int& encode_failures) {
  int n = 0;
  const auto next = [&]() -> hal::CanFrame& { return out[static_cast<std::size_t>(n)]; };
  if (select.position) {
    can::PositionRapid m;
    if (!select.not_available) {
      double lat = 0.0;
      double lon = 0.0;
      can::local_to_geodetic(can::GeoOrigin{origin_latitude_deg, origin_longitude_deg}, chi[kX], chi[kY], lat, lon);
      m.latitude_deg = lat;
      m.longitude_deg = lon;
    }
    if (can::encode(m, id_of(can::kPgnPositionRapid, source), next()) == can::CodecStatus::kOk) { ++n; } else { ++encode_failures; }
  }
  if (select.attitude) {
    can::Attitude m;
    m.sid = sid;
    if (!select.not_available) {
      m.yaw_rad = wrap_angle_rad(chi[kPsi]);
      m.roll_rad = chi[kPhi];
    }
    if (can::encode(m, id_of(can::kPgnAttitude, source), next()) == can::CodecStatus::kOk) { ++n; } else { ++encode_failures; }
  }
  if (select.rate_of_turn) {
    can::RateOfTurn m;
    m.sid = sid;
    m.rate_radps = chi[kR] * std::cos(chi[kPhi]);  // heading rate psi' (docs/can.md)
    if (can::encode(m, id_of(can::kPgnRateOfTurn, source), next()) == can::CodecStatus::kOk) { ++n; } else { ++encode_failures; }
  }
  if (select.roll_rate) {
    can::RollRate m;
    m.sid = sid;
    m.roll_rate_radps = chi[kP];
    if (can::encode(m, id_of(can::kPgnRollRate, source), next()) == can::CodecStatus::kOk) { ++n; } else { ++encode_failures; }
  }
  if (select.speed) {
    can::SpeedComponents m;
    // The simulated current acts as a force, so water- and ground-referenced speeds coincide.
    m.water_longitudinal_mps = chi[kU];
    m.water_transverse_mps = chi[kV];
    m.ground_longitudinal_mps = chi[kU];
    m.ground_transverse_mps = chi[kV];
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
