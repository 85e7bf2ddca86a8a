#pragma once
/// The firmware configuration of each vessel of a simulated case (the files in firmware/config/
/// are this text, written by `usv-sim firmware-config`).
#include <cstdint>
#include <string>

#include "scenario.hpp"

namespace usv::sim {

/// Local origin of the simulated cases (an arbitrary point at sea: Oslofjord).
inline constexpr double kOriginLatitudeDeg = 59.8;
inline constexpr double kOriginLongitudeDeg = 10.6;

/// Static NMEA 2000 addresses of the simulated bus: vessel i's controller and its sensors.
constexpr std::uint8_t controller_address(int vessel) { return static_cast<std::uint8_t>(0x10 + vessel); }
constexpr std::uint8_t sensor_address(int vessel) { return static_cast<std::uint8_t>(0x20 + vessel); }
/// The UDP port of vessel i's fleet link in the generated configurations (one host: HIL's VM).
constexpr int link_port(int vessel) { return 47100 + vessel; }

/// The configuration file text of vessel 0..2 for `scenario` and a controller variant.
std::string firmware_config_text(const Scenario& scenario, int vessel, bool article_variant = false);

}  // namespace usv::sim
