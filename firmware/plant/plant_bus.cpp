#include "plant_bus.hpp"

#include <cmath>

#include "can/codec.hpp"
#include "can/identifier.hpp"
#include "can/pgn.hpp"

namespace usv::plant {

PlantBus::PlantBus(hal::CanBus& bus, double origin_latitude_deg, double origin_longitude_deg)
    : bus_(bus), origin_latitude_deg_(origin_latitude_deg), origin_longitude_deg_(origin_longitude_deg) {}

bool PlantBus::add_vessel(int index, std::uint8_t sensor_address, std::uint8_t controller_address) {
  if (index < 0 || index >= kMaxPlantVessels) return false;
  Vessel& v = vessels_[static_cast<std::size_t>(index)];
  v = Vessel{};
  v.registered = true;
  v.sensor_address = sensor_address;
  v.controller_address = controller_address;
  return true;
}

hal::CanStatus PlantBus::send(const hal::CanFrame& frame) {
  const hal::CanStatus st = bus_.send(frame);
  switch (st) {
    case hal::CanStatus::kOk: ++counters_.frames_sent; break;
    case hal::CanStatus::kBusy: ++counters_.send_busy; break;
    case hal::CanStatus::kDown: ++counters_.send_down; break;
    default: ++counters_.send_errors; break;
  }
  return st;
}

PublishedSensors PlantBus::publish(int index, const State& chi, const SensorSelection& select) {
  PublishedSensors p;
  if (index < 0 || index >= kMaxPlantVessels || !vessels_[static_cast<std::size_t>(index)].registered) return p;
  Vessel& v = vessels_[static_cast<std::size_t>(index)];
  p.sid = v.sid;
  p.fast_sequence = v.fast_sequence;
  p.selection = select;
  p.values = fw::sensor_values(chi, origin_latitude_deg_, origin_longitude_deg_);
  fw::SensorFrames frames{};
  const int n = fw::sensor_frames(p.values, v.sensor_address, v.sid, select, v.fast_sequence, frames, p.encode_failures);
  for (int k = 0; k < n; ++k) {
    switch (send(frames[static_cast<std::size_t>(k)])) {
      case hal::CanStatus::kOk: ++p.frames_sent; break;
      case hal::CanStatus::kBusy: ++p.frames_busy; break;
      case hal::CanStatus::kDown: ++p.frames_down; break;
      default: ++p.frames_failed; break;
    }
  }
  counters_.sensor_encode_failures += p.encode_failures;
  // SIDs run 0..249 (can-notes.md: 250..255 are reserved); the fast-packet sequence is 3 bits.
  v.sid = static_cast<std::uint8_t>((v.sid + 1) % 250);
  v.fast_sequence = static_cast<std::uint8_t>((v.fast_sequence + 1) & 7u);
  return p;
}

int PlantBus::publish_sample(int index, const SensorSample& sample) {
  if (index < 0 || index >= kMaxPlantVessels || !vessels_[static_cast<std::size_t>(index)].registered) return 0;
  Vessel& v = vessels_[static_cast<std::size_t>(index)];
  std::array<hal::CanFrame, kMaxSampleFrames> frames{};
  int failures = 0;
  const int n = sensor_sample_frames(sample, can::GeoOrigin{origin_latitude_deg_, origin_longitude_deg_},
                                     v.sensor_address, v.sid, v.fast_sequence, frames, failures);
  counters_.sensor_encode_failures += failures;
  int sent = 0;
  for (int k = 0; k < n; ++k) sent += send(frames[static_cast<std::size_t>(k)]) == hal::CanStatus::kOk ? 1 : 0;
  v.sid = static_cast<std::uint8_t>((v.sid + 1) % 250);
  if (sample.message == SensorMessage::kGnssPosition || sample.message == SensorMessage::kSpeedLog) {
    v.fast_sequence = static_cast<std::uint8_t>((v.fast_sequence + 1) & 7u);
  }
  return sent;
}

hal::CanStatus PlantBus::publish_time(int index, std::int64_t gnss_unix_ns) {
  if (index < 0 || index >= kMaxPlantVessels || !vessels_[static_cast<std::size_t>(index)].registered) {
    return hal::CanStatus::kError;
  }
  Vessel& v = vessels_[static_cast<std::size_t>(index)];
  can::SystemTime msg;
  msg.sid = v.sid;
  hal::CanFrame frame;
  can::Identifier id;
  id.priority = can::default_priority(can::kPgnSystemTime);
  id.pgn = can::kPgnSystemTime;
  id.source = v.sensor_address;
  if (can::system_time_from_unix_ns(gnss_unix_ns, msg) != can::CodecStatus::kOk ||
      can::encode(msg, id, frame) != can::CodecStatus::kOk) {
    ++counters_.sensor_encode_failures;
    return hal::CanStatus::kError;
  }
  return send(frame);
}

int PlantBus::vessel_of_controller(std::uint8_t source) const {
  for (int i = 0; i < kMaxPlantVessels; ++i) {
    const Vessel& v = vessels_[static_cast<std::size_t>(i)];
    if (v.registered && v.controller_address != 0xFF && v.controller_address == source) return i;
  }
  return -1;
}

bool PlantBus::receive(ReceivedFromVessel& out) {
  hal::ReceivedFrame rx;
  if (bus_.receive(rx) != hal::CanStatus::kOk) return false;
  ++counters_.frames_received;
  out = ReceivedFromVessel{};
  out.receive_time_ns = rx.receive_time_ns;
  const can::Identifier id = can::unpack_identifier(rx.frame.id);
  out.vessel = vessel_of_controller(id.source);
  if (out.vessel < 0) {
    ++counters_.frames_ignored;
    return true;
  }
  if (id.pgn == can::kPgnForceCommand) {
    can::ForceCommand cmd;
    const bool ok = can::decode(rx.frame.data.data(), rx.frame.length, cmd) == can::CodecStatus::kOk && cmd.tau_u_n &&
                    cmd.tau_p_nm && cmd.tau_r_nm && std::isfinite(*cmd.tau_u_n) && std::isfinite(*cmd.tau_p_nm) &&
                    std::isfinite(*cmd.tau_r_nm);
    if (!ok) {
      out.kind = FrameKind::kCommandRejected;
      ++counters_.commands_rejected;
      return true;
    }
    out.kind = FrameKind::kCommand;
    out.tau = Input(*cmd.tau_u_n, *cmd.tau_p_nm, *cmd.tau_r_nm);
    ++counters_.commands_accepted;
    return true;
  }
  if (id.pgn == can::kPgnControllerStatus) {
    if (can::decode(rx.frame.data.data(), rx.frame.length, out.status) != can::CodecStatus::kOk) {
      out.kind = FrameKind::kStatusRejected;
      ++counters_.status_rejected;
      return true;
    }
    out.kind = FrameKind::kStatus;
    ++counters_.status_accepted;
    return true;
  }
  out.kind = FrameKind::kIgnored;
  ++counters_.frames_ignored;
  return true;
}

}  // namespace usv::plant
