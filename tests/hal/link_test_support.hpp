#pragma once
// Datagrams numbered in their first four bytes (the rest a fixed pattern), so that order, copies,
// losses and corruption can be read back from what arrives.
#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/fleet_link.hpp"

namespace usv::hal::test {

struct NumberedDatagram {
  std::array<std::uint8_t, kMaxDatagramBytes> data{};
  std::size_t length = 0;
};

inline NumberedDatagram numbered_datagram(std::uint32_t number, std::size_t length = 16) {
  NumberedDatagram d;
  d.length = length < 4 ? 4 : length;
  for (std::size_t i = 0; i < 4; ++i) d.data[i] = static_cast<std::uint8_t>(number >> (8 * i));
  for (std::size_t i = 4; i < d.length; ++i) d.data[i] = static_cast<std::uint8_t>(0x5A ^ i);
  return d;
}

inline std::uint32_t number_of(const ReceivedDatagram& d) {
  std::uint32_t number = 0;
  for (std::size_t i = 0; i < 4 && i < d.length; ++i) {
    number |= static_cast<std::uint32_t>(d.data[i]) << (8 * i);
  }
  return number;
}

inline LinkStatus send_numbered(FleetLink& link, std::uint32_t number, std::size_t length = 16) {
  const NumberedDatagram d = numbered_datagram(number, length);
  return link.send(d.data.data(), d.length);
}

}  // namespace usv::hal::test
