#pragma once
// Shared pieces of the fleet-link tests: fixed keys, a fixed clock, messages with every field
// used, and re-signing of hand-made datagrams.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <vector>

#include "link/datagram.hpp"
#include "link/fleet_key.hpp"
#include "link/link_receiver.hpp"
#include "link/link_sender.hpp"
#include "link/messages.hpp"

namespace usv::link::test {

/// 2027-01-15T08:00:00Z in ns since the Unix epoch: the tests' GNSS "now".
inline constexpr std::int64_t kNowNs = 1'800'000'000'000'000'000;
inline constexpr std::int64_t kMsNs = 1'000'000;

inline const std::uint8_t* test_key_bytes() {
  static const std::array<std::uint8_t, kKeyBytes> bytes = [] {
    std::array<std::uint8_t, kKeyBytes> b{};
    for (std::size_t i = 0; i < b.size(); ++i) b[i] = static_cast<std::uint8_t>(0xA5u ^ (i * 37u));
    return b;
  }();
  return bytes.data();
}
inline const std::uint8_t* other_key_bytes() {
  static const std::array<std::uint8_t, kKeyBytes> bytes = [] {
    std::array<std::uint8_t, kKeyBytes> b{};
    for (std::size_t i = 0; i < b.size(); ++i) b[i] = static_cast<std::uint8_t>(0x3Cu + i);
    return b;
  }();
  return bytes.data();
}

/// libsodium initialised once per test program.
inline void expect_crypto_ready() { ASSERT_EQ(init_crypto(), CryptoStatus::kOk); }

using Bytes = std::vector<std::uint8_t>;

/// A trajectory with every field non-trivial: a leader turning to starboard at 1.2 m/s.
inline LeaderTrajectory sample_trajectory(int count = kTrajectoryMaxPoints) {
  LeaderTrajectory t;
  t.time_s = 123.45;
  t.stride_steps = 4;
  t.count = count;
  for (int i = 0; i < count; ++i) {
    TrajectoryPoint& p = t.points[static_cast<std::size_t>(i)];
    p.x_m = 1520.1234 + 0.48 * i;
    p.y_m = -310.9876 + 0.12 * i;
    p.vx_mps = 1.2 - 0.01 * i;
    p.vy_mps = 0.3 + 0.02 * i;
    p.ax_mps2 = -0.0123 * i;
    p.ay_mps2 = 0.0456;
    p.heading_rad = 0.25 + 0.05 * i;
    p.heading_rate_radps = 0.1234;
    p.heading_accel_radps2 = -0.0042;
  }
  return t;
}

/// A beacon with every field non-trivial.
inline StateBeacon sample_beacon(int count = kBeaconMaxPoints) {
  StateBeacon b;
  b.x_m = 1510.0004;
  b.y_m = -305.5;
  b.vx_mps = 1.1;
  b.vy_mps = -0.25;
  b.heading_rad = 5.9;
  b.mode = VesselMode::kDegraded;
  b.stride_s = 0.05;
  b.count = count;
  for (int i = 0; i < count; ++i) {
    b.points[static_cast<std::size_t>(i)].x_m = 1510.0 + 0.055 * (i + 1);
    b.points[static_cast<std::size_t>(i)].y_m = -305.5 - 0.0125 * (i + 1);
  }
  return b;
}

/// One signed datagram of `msg` from a fresh sender (vessel `sender`, fleet `fleet`) at `sequence`.
template <typename Msg>
Bytes build(const FleetKey& key, std::uint8_t sender, std::uint64_t sequence, std::int64_t send_ns, const Msg& msg,
            std::uint16_t fleet = 7) {
  LinkSender s(key, SenderConfig{fleet, sender}, sequence);
  Bytes out(kMaxDatagramBytes);
  std::size_t length = 0;
  EXPECT_EQ(s.build(msg, send_ns, out.data(), out.size(), length), EncodeStatus::kOk);
  out.resize(length);
  return out;
}

/// Recomputes the tag of a datagram after its bytes were edited (the sender's key, so the MAC
/// passes and the checks after it are reached). Needs at least kTagBytes bytes.
inline void resign(const FleetKey& key, Bytes& datagram) {
  const std::size_t n = datagram.size() - kTagBytes;
  compute_tag(key, datagram.data(), n, datagram.data() + n);
}

}  // namespace usv::link::test
