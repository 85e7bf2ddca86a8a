// 29-bit identifier layout (can-notes.md): priority 28-26, EDP/DP 25-24, PF 23-16, PS 15-8, SA 7-0.
#include "can/identifier.hpp"

#include "can/pgn.hpp"

namespace usv::can {

std::uint32_t pack_identifier(const Identifier& id) {
  std::uint32_t pgn = id.pgn & 0x3FFFFu;
  if (is_pdu1(pgn)) pgn = (pgn & 0x3FF00u) | id.destination;
  return ((std::uint32_t{id.priority} & 0x7u) << 26) | (pgn << 8) | id.source;
}

Identifier unpack_identifier(std::uint32_t id29) {
  Identifier id;
  id.priority = static_cast<std::uint8_t>((id29 >> 26) & 0x7u);
  id.source = static_cast<std::uint8_t>(id29 & 0xFFu);
  const std::uint32_t pgn = (id29 >> 8) & 0x3FFFFu;
  if (is_pdu1(pgn)) {
    id.pgn = pgn & 0x3FF00u;
    id.destination = static_cast<std::uint8_t>(pgn & 0xFFu);
  } else {
    id.pgn = pgn;
    id.destination = kAddressGlobal;
  }
  return id;
}

bool is_fast_packet(std::uint32_t pgn) {
  if (pgn == kPgnSpeedComponents || pgn == kPgnGnssPositionData || pgn == kPgnLeaderTrajectory) return true;
  // Proprietary fast-packet ranges are fast by definition: 0x1EF00 addressed, 0x1FF00-0x1FFFF broadcast.
  return pgn == 0x1EF00u || (pgn >= 0x1FF00u && pgn <= 0x1FFFFu);
}

std::uint8_t default_priority(std::uint32_t pgn) {
  switch (pgn) {
    case kPgnPositionRapid:
    case kPgnRateOfTurn:
    case kPgnSpeedComponents:
    case kPgnVesselHeading:
    case kPgnCogSogRapid:
    case kPgnSpeedWater:
    case kPgnRollRate:
    case kPgnForceCommand:
    case kPgnRudder:
    case kPgnThrusterControl: return 2;
    case kPgnAttitude:
    case kPgnSystemTime:
    case kPgnGnssPositionData:
    case kPgnLeaderTrajectory: return 3;
    default: return 6;
  }
}

}  // namespace usv::can
