#pragma once
// NMEA 2000 parameter group number of a 29-bit identifier, for fault filters only (the codec in
// hal/can has its own; this one keeps the simulator independent of it).
#include <cstdint>

namespace usv::hal::sim {

constexpr std::uint32_t pgn_of(std::uint32_t id) {
  const std::uint32_t data_page = (id >> 24) & 0x1U;
  const std::uint32_t pdu_format = (id >> 16) & 0xFFU;
  const std::uint32_t pdu_specific = (id >> 8) & 0xFFU;
  // PDU1 (PF < 240): PS is a destination address, not part of the PGN.
  return (data_page << 16) | (pdu_format << 8) | (pdu_format >= 240 ? pdu_specific : 0U);
}

}  // namespace usv::hal::sim
