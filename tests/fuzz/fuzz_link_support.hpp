#pragma once
// The fuzz_link_receiver input format, shared by the target and the seed writer (make_seeds.cpp).
//
// Input: [config byte] then records [ctrl][len][dt][len bytes of datagram], until the input ends.
//   config byte c: vessel_count = 3 + c % 7 (3..9), own_id = 1 + (c / 7) % (vessel_count - 1),
//                  leader 0, fleet 7, max age 1 s, clock tolerance 0.25 s (c = 0: vessel 1 of 3).
//   ctrl bit 0:    re-sign: the last 16 bytes are replaced by the tag of the others under the
//                  fuzz key, so the checks after the MAC are reached;
//   ctrl bits 1-2: bits 8-9 of the length (0..1023 bytes, beyond kMaxDatagramBytes);
//   ctrl bit 3:    offer the record a second time at once (an accepted one must be kReplayed);
//   dt:            the receiver's clock advances dt x 10 ms before the record.
// The datagram lives in a heap block of exactly its length, so ASan sees any read past it.
#include <array>
#include <cstdint>
#include <vector>

#include "link/datagram.hpp"
#include "link/link_receiver.hpp"

namespace usv::fuzz {

/// The fleet key of the fuzz target and its seeds.
inline std::array<std::uint8_t, 32> link_fuzz_key() {
  std::array<std::uint8_t, 32> k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(0x11u * (i + 1));
  return k;
}

/// The receiver's clock at the start of an input (2027-01-15T08:00:00Z).
inline constexpr std::int64_t kLinkFuzzStartNs = 1'800'000'000'000'000'000;
inline constexpr std::int64_t kLinkFuzzTickNs = 10'000'000;

inline link::ReceiverConfig link_fuzz_config(std::uint8_t c) {
  link::ReceiverConfig config;
  config.vessel_count = static_cast<std::uint8_t>(3 + c % 7);
  config.own_id = static_cast<std::uint8_t>(1 + (c / 7) % (config.vessel_count - 1));
  config.leader_id = 0;
  config.fleet_id = 7;
  config.max_age_s = 1.0;
  config.max_future_s = 0.25;
  return config;
}

inline constexpr std::uint8_t kLinkResign = 0x01;
inline constexpr std::uint8_t kLinkTwice = 0x08;

/// Appends one record (the length's bits 8-9 go into ctrl).
inline void append_link_record(std::vector<std::uint8_t>& input, std::uint8_t ctrl, std::uint8_t dt,
                               const std::vector<std::uint8_t>& datagram) {
  const std::size_t n = datagram.size() & 0x3FFu;
  input.push_back(static_cast<std::uint8_t>((ctrl & ~0x06u) | ((n >> 8) << 1)));
  input.push_back(static_cast<std::uint8_t>(n & 0xFFu));
  input.push_back(dt);
  input.insert(input.end(), datagram.begin(), datagram.begin() + static_cast<std::ptrdiff_t>(n));
}

}  // namespace usv::fuzz
