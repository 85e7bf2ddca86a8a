// Fuzz target: the fleet link's receiver (hal/link: parse_header, the tag, the payload decoders,
// the replay window, the age checks), over a sequence of datagrams (fuzz_link_support.hpp).
//
// What the receiver promises and is checked here (docs/link.md, "Receiver"):
//  - a status of the nine, exactly one counter grows per call, the counters add up to the calls;
//  - `out` is untouched unless kAccepted;
//  - on kAccepted: the sender is in the fleet and not this vessel, a trajectory comes from the
//    leader, the send time lies in [now - max age, now + tolerance], the sequence number is now
//    a duplicate in its sender's window, every decoded value is finite and in its field's range;
//    header and payload re-encode to exactly the received bytes and the tag recomputes to the
//    received one (the encoding is canonical: one datagram per message);
//  - the same datagram offered again at once is never accepted (kReplayed);
//  - an unsigned record (ctrl bit 0 clear) is accepted only if its tag is the real one, so
//    random bytes are never accepted: checked by recomputing the tag.
#include <cmath>
#include <cstring>
#include <memory>
#include <numbers>

#include "fuzz_link_support.hpp"
#include "fuzz_support.hpp"
#include "link/datagram.hpp"
#include "link/fleet_key.hpp"
#include "link/link_receiver.hpp"

namespace {

using namespace usv::link;
using usv::fuzz::ByteReader;

void check_value(double v, double lo, double hi, const char* what) {
  FUZZ_CHECK(std::isfinite(v), what);
  FUZZ_CHECK(v >= lo && v <= hi, what);
}

constexpr double kS32M = 2147483.648, kS16M = 32.768, kTwoPi = 2.0 * std::numbers::pi;

void check_trajectory(const LeaderTrajectory& t) {
  FUZZ_CHECK(std::isfinite(t.time_s), "trajectory time finite");
  FUZZ_CHECK(t.stride_steps >= 1 && t.stride_steps <= 255, "trajectory stride 1..255");
  FUZZ_CHECK(t.count >= 0 && t.count <= kTrajectoryMaxPoints, "trajectory count 0..11");
  for (int i = 0; i < t.count; ++i) {
    const TrajectoryPoint& p = t.points[static_cast<std::size_t>(i)];
    check_value(p.x_m, -kS32M, kS32M, "trajectory x");
    check_value(p.y_m, -kS32M, kS32M, "trajectory y");
    check_value(p.vx_mps, -kS16M, kS16M, "trajectory vx");
    check_value(p.vy_mps, -kS16M, kS16M, "trajectory vy");
    check_value(p.ax_mps2, -kS16M, kS16M, "trajectory ax");
    check_value(p.ay_mps2, -kS16M, kS16M, "trajectory ay");
    check_value(p.heading_rad, 0.0, kTwoPi, "trajectory heading");
    FUZZ_CHECK(p.heading_rad < kTwoPi, "trajectory heading below 2 pi");
    check_value(p.heading_rate_radps, -6.5536, 6.5536, "trajectory heading rate");
    check_value(p.heading_accel_radps2, -kS16M, kS16M, "trajectory heading acceleration");
  }
}

void check_beacon(const StateBeacon& b) {
  check_value(b.x_m, -kS32M, kS32M, "beacon x");
  check_value(b.y_m, -kS32M, kS32M, "beacon y");
  check_value(b.vx_mps, -kS16M, kS16M, "beacon vx");
  check_value(b.vy_mps, -kS16M, kS16M, "beacon vy");
  check_value(b.heading_rad, 0.0, kTwoPi, "beacon heading");
  FUZZ_CHECK(b.heading_rad < kTwoPi, "beacon heading below 2 pi");
  FUZZ_CHECK(static_cast<unsigned>(b.mode) < kVesselModeCount, "beacon mode");
  check_value(b.stride_s, 0.001, 65.535, "beacon stride");
  FUZZ_CHECK(b.count >= 0 && b.count <= kBeaconMaxPoints, "beacon count 0..21");
  for (int i = 0; i < b.count; ++i) {
    check_value(b.points[static_cast<std::size_t>(i)].x_m, -kS32M, kS32M, "beacon point x");
    check_value(b.points[static_cast<std::size_t>(i)].y_m, -kS32M, kS32M, "beacon point y");
  }
}

// The received datagram rebuilt from what the receiver made of it: must be the same bytes.
void check_canonical(const FleetKey& key, const Received& r, const std::uint8_t* data, std::size_t length) {
  std::uint8_t again[kMaxDatagramBytes] = {};
  write_header(r.header, again);
  std::size_t payload = 0;
  const EncodeStatus e =
      r.header.type == MessageType::kLeaderTrajectory
          ? encode_payload(r.trajectory, again + kHeaderBytes, kMaxDatagramBytes - kHeaderBytes, payload)
          : encode_payload(r.beacon, again + kHeaderBytes, kMaxDatagramBytes - kHeaderBytes, payload);
  FUZZ_CHECK(e == EncodeStatus::kOk, "an accepted message encodes again");
  FUZZ_CHECK(datagram_bytes(payload) == length, "same length after re-encoding");
  compute_tag(key, again, kHeaderBytes + payload, again + kHeaderBytes + payload);
  FUZZ_CHECK(std::memcmp(again, data, length) == 0, "re-encoding gives the received bytes");
}

struct Fixture {
  Fixture() : key(usv::fuzz::link_fuzz_key().data()) {
    FUZZ_CHECK(init_crypto() == CryptoStatus::kOk, "sodium_init");
  }
  FleetKey key;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Fixture fixture;
  const FleetKey& key = fixture.key;
  ByteReader in(data, size);
  const ReceiverConfig config = usv::fuzz::link_fuzz_config(in.byte());
  LinkReceiver rx(key, config);
  std::int64_t now = usv::fuzz::kLinkFuzzStartNs;
  std::uint64_t calls = 0;
  auto out = std::make_unique<Received>();

  // Offers one datagram and checks everything promised about the outcome.
  const auto offer = [&](const std::uint8_t* d, std::size_t n) {
    const ReceiverCounters before = rx.counters();
    auto saved = std::make_unique<Received>();
    std::memcpy(static_cast<void*>(saved.get()), out.get(), sizeof(Received));
    const ReceiveStatus s = rx.accept(d, n, now, *out);
    ++calls;
    const auto index = static_cast<std::size_t>(s);
    FUZZ_CHECK(index < kReceiveStatusCount, "status is one of the nine");
    FUZZ_CHECK(rx.counters().total() == calls, "counters add up to the calls");
    FUZZ_CHECK(rx.counters().of(s) == before.of(s) + 1, "the status's counter grew by one");
    if (s != ReceiveStatus::kAccepted) {
      FUZZ_CHECK(std::memcmp(static_cast<const void*>(saved.get()), out.get(), sizeof(Received)) == 0,
                 "out written although the datagram was refused");
      return s;
    }
    const DatagramHeader& h = out->header;
    FUZZ_CHECK(h.sender_id < config.vessel_count && h.sender_id != config.own_id, "accepted sender in the fleet");
    FUZZ_CHECK(h.fleet_id == config.fleet_id, "accepted fleet id");
    FUZZ_CHECK(h.type != MessageType::kLeaderTrajectory || h.sender_id == config.leader_id,
               "accepted trajectory from the leader");
    FUZZ_CHECK(h.send_time_ns >= now - 1'000'000'000 && h.send_time_ns <= now + 250'000'000, "accepted send time");
    FUZZ_CHECK(rx.window(h.sender_id).check(h.sequence) == ReplayWindow::Verdict::kDuplicate,
               "accepted number recorded in the window");
    FUZZ_CHECK(tag_matches(key, d, n - kTagBytes, d + n - kTagBytes), "accepted tag is the real one");
    if (h.type == MessageType::kLeaderTrajectory) {
      check_trajectory(out->trajectory);
    } else {
      check_beacon(out->beacon);
    }
    check_canonical(key, *out, d, n);
    return s;
  };

  while (!in.empty()) {
    const std::uint8_t ctrl = in.byte();
    const std::size_t length = in.byte() | (static_cast<std::size_t>((ctrl >> 1) & 3u) << 8);
    now += static_cast<std::int64_t>(in.byte()) * usv::fuzz::kLinkFuzzTickNs;
    std::unique_ptr<std::uint8_t[]> datagram(new std::uint8_t[length == 0 ? 1 : length]);
    std::size_t got = 0;
    const std::uint8_t* bytes = in.take(length, got);
    std::memset(datagram.get(), 0, length == 0 ? 1 : length);
    if (got > 0) std::memcpy(datagram.get(), bytes, got);
    if ((ctrl & usv::fuzz::kLinkResign) != 0 && length >= kTagBytes) {
      compute_tag(key, datagram.get(), length - kTagBytes, datagram.get() + length - kTagBytes);
    }
    const ReceiveStatus s = offer(datagram.get(), length);
    if ((ctrl & usv::fuzz::kLinkTwice) != 0 || s == ReceiveStatus::kAccepted) {
      const ReceiveStatus again = offer(datagram.get(), length);
      FUZZ_CHECK(again != ReceiveStatus::kAccepted, "the same datagram accepted twice");
      if (s == ReceiveStatus::kAccepted) FUZZ_CHECK(again == ReceiveStatus::kReplayed, "a repeat is kReplayed");
    }
  }
  return 0;
}
