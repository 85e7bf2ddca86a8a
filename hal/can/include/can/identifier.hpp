#pragma once
// NMEA 2000 / J1939 29-bit identifier: priority, PGN, source, destination.
#include <cstdint>

namespace usv::can {

inline constexpr std::uint8_t kAddressNull = 254;
inline constexpr std::uint8_t kAddressGlobal = 255;

struct Identifier {
  std::uint8_t priority = 6;  // 0 (highest) .. 7; masked to 3 bits when packed
  std::uint32_t pgn = 0;      // 18 bits (EDP, DP, PF, PS)
  std::uint8_t source = kAddressNull;
  std::uint8_t destination = kAddressGlobal;  // used only for PDU1 (PF < 240)
};

// True when the PGN is addressed (PDU1, PF < 240): the PS byte carries the destination.
constexpr bool is_pdu1(std::uint32_t pgn) { return ((pgn >> 8) & 0xFFu) < 240u; }

// PDU1 puts destination in PS (the PGN's low byte is ignored); PDU2 ignores destination.
std::uint32_t pack_identifier(const Identifier& id);
// Inverse of pack_identifier; PDU2 identifiers report destination 255 (global).
Identifier unpack_identifier(std::uint32_t id29);

}  // namespace usv::can
