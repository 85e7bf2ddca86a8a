#pragma once
// The PGNs of our bus, their transport (single / fast-packet) and default priorities (docs/can.md).
#include <cstddef>
#include <cstdint>

namespace usv::can {

// Standard NMEA 2000 PGNs.
inline constexpr std::uint32_t kPgnPositionRapid = 129025;
inline constexpr std::uint32_t kPgnAttitude = 127257;
inline constexpr std::uint32_t kPgnRateOfTurn = 127251;
inline constexpr std::uint32_t kPgnSpeedComponents = 130578;
inline constexpr std::uint32_t kPgnRudder = 127245;
inline constexpr std::uint32_t kPgnThrusterControl = 128006;
inline constexpr std::uint32_t kPgnSystemTime = 126992;
inline constexpr std::uint32_t kPgnVesselHeading = 127250;
inline constexpr std::uint32_t kPgnCogSogRapid = 129026;
inline constexpr std::uint32_t kPgnSpeedWater = 128259;         // canboat "Speed": water and ground
inline constexpr std::uint32_t kPgnGnssPositionData = 129029;   // fast-packet, 43 bytes + 4 per station

// Proprietary PGNs of ours: single-frame broadcast 0xFF10..0xFF12, fast-packet broadcast 0x1FF10.
inline constexpr std::uint32_t kPgnRollRate = 0xFF10;           // 65296
inline constexpr std::uint32_t kPgnForceCommand = 0xFF11;       // 65297
inline constexpr std::uint32_t kPgnControllerStatus = 0xFF12;   // 65298
inline constexpr std::uint32_t kPgnLeaderTrajectory = 0x1FF10;  // 130832

// Proprietary header: manufacturer 2044, reserved bits 11-12 = 1, industry 4 (marine) -> FC 9F.
// 2044 is the highest 11-bit code that is a value: 2045..2047 are reserved / error / not available
// (docs/can.md), and canboat assigns codes only up to 1863 (docs/can.md, "Framing").
inline constexpr std::uint16_t kManufacturerCode = 2044;
inline constexpr std::uint8_t kIndustryMarine = 4;
inline constexpr std::uint16_t kProprietaryHeader =
    static_cast<std::uint16_t>(kManufacturerCode | (3u << 11) | (unsigned{kIndustryMarine} << 13));

inline constexpr std::size_t kFastPacketMaxBytes = 223;

// True for the fast-packet PGNs of our table and the proprietary fast-packet ranges.
bool is_fast_packet(std::uint32_t pgn);
// Default priority of a PGN on our bus (sensors 2-3, commands 2, status 6, trajectory 3, system
// time and GNSS position data 3 as canboat); 6 if unknown.
std::uint8_t default_priority(std::uint32_t pgn);

}  // namespace usv::can
