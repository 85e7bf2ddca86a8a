// Writes the binary seed inputs of tests/fuzz/corpus/ from the real encoders (not a fuzzer):
//
//   cmake --build --preset fuzz --target fuzz_make_seeds && build/fuzz/bin/fuzz_make_seeds tests/fuzz/corpus
//
// fuzz_can_decoders: one encoded message per decoder (plus not-available fields, the can-notes
// attitude example, a short frame); fuzz_reassembler: frame sequences of encoded fast-packet
// messages (two messages, interleaved sources, a lost frame, a duplicate, an injected message);
// fuzz_qp_solver: a few small convex problems in the target's number encoding; fuzz_qp_reader: a
// two-record QPSEQv1 file; fuzz_link_receiver: signed fleet-link datagrams of both messages
// (accepted, replayed, reordered, own id, wrong role, stale, a re-signed bad field). The text seeds (configurations, scenarios, text QPs) are copies of the
// shipped files and are not written here.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "can/codec.hpp"
#include "can/fast_packet.hpp"
#include "can/identifier.hpp"
#include "can/pgn.hpp"
#include "fuzz_link_support.hpp"
#include "link/fleet_key.hpp"
#include "link/link_sender.hpp"

namespace {

using namespace usv::can;
using Bytes = std::vector<std::uint8_t>;

std::string g_root;

void write(const std::string& target, const std::string& name, const Bytes& bytes) {
  const std::string path = g_root + "/" + target + "/" + name;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr || std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size() || std::fclose(f) != 0) {
    std::fprintf(stderr, "fuzz_make_seeds: cannot write %s\n", path.c_str());
    std::exit(1);
  }
}

void check(CodecStatus s, const char* what) {
  if (s != CodecStatus::kOk) {
    std::fprintf(stderr, "fuzz_make_seeds: encoding %s failed: %s\n", what, to_string(s));
    std::exit(1);
  }
}

// fuzz_can_decoders input of a single frame: [selector][dlc][data].
template <typename Msg>
Bytes single(unsigned selector, const Msg& m) {
  usv::hal::CanFrame f;
  check(encode(m, Identifier{}, f), "single frame");
  Bytes b = {static_cast<std::uint8_t>(selector), f.length};
  b.insert(b.end(), f.data.begin(), f.data.begin() + f.length);
  return b;
}

// fuzz_can_decoders input of a fast-packet payload: [selector][unused][payload].
template <typename Msg>
Bytes fast(unsigned selector, const Msg& m) {
  std::uint8_t payload[kFastPacketMaxBytes];
  std::size_t length = 0;
  check(encode_payload(m, payload, length), "payload");
  Bytes b = {static_cast<std::uint8_t>(selector), 0};
  b.insert(b.end(), payload, payload + length);
  return b;
}

LeaderTrajectory trajectory(int count) {
  LeaderTrajectory t;
  t.time_ms = 123456;
  t.stride_steps = 2;
  t.count = static_cast<std::uint8_t>(count);
  for (int i = 0; i < count; ++i) {
    TrajectoryPoint& p = t.points[static_cast<std::size_t>(i)];
    p.x_m = 10.0 + 0.16 * i;
    p.y_m = 4.0 + 0.064 * i;
    p.vx_mps = 0.8;
    p.vy_mps = 0.32;
    p.ax_mps2 = 0.01 * i;
    p.heading_rad = 0.38 + 0.6 * i;
    p.heading_rate_radps = 0.02;
    p.heading_accel_radps2 = -0.001;
  }
  return t;
}

void can_decoder_seeds() {
  const std::string t = "fuzz_can_decoders";
  write(t, "position", single(0, PositionRapid{59.8123456, 10.6123456}));
  write(t, "position_na", single(0, PositionRapid{std::nullopt, std::nullopt}));
  write(t, "attitude", single(1, Attitude{1, 0.5, -0.01, 0.1}));  // the can-notes example
  write(t, "attitude_na", single(1, Attitude{255, std::nullopt, 0.2, std::nullopt}));
  write(t, "rate_of_turn", single(2, RateOfTurn{7, 0.05}));
  SpeedComponents speed;
  speed.water_longitudinal_mps = 1.5;
  speed.water_transverse_mps = -0.2;
  speed.ground_longitudinal_mps = 1.6;
  write(t, "speed_components", fast(3, speed));
  write(t, "roll_rate", single(4, RollRate{3, -0.3}));
  write(t, "force_command", single(5, ForceCommand{17, 25.0, -1.5, 3.25}));
  write(t, "force_command_na", single(5, ForceCommand{63, std::nullopt, std::nullopt, 0.0}));
  write(t, "rudder", single(6, RudderOrder{0, 2, 0.3, std::nullopt}));
  ThrusterControl thr;
  thr.sid = 1;
  thr.direction = 1;
  thr.power_enable = true;
  thr.speed_percent = 50.0;
  thr.command_timeout_s = 0.1;
  thr.azimuth_rad = 1.57;
  write(t, "thruster", single(7, thr));
  ControllerStatus st;
  st.mode = ControllerMode::kFailsafe;
  st.reason = FailsafeReason::kLeaderStale;
  st.solver_status = 2;
  st.solver_iterations = 14;
  st.fallback = true;
  st.step_time_s = 0.0021;
  st.overrun_count = 300;
  write(t, "status", single(8, st));
  write(t, "trajectory_0", fast(9, trajectory(0)));
  write(t, "trajectory_3", fast(9, trajectory(3)));
  write(t, "trajectory_11", fast(9, trajectory(11)));
  Bytes short_frame = single(1, Attitude{1, 0.5, -0.01, 0.1});
  short_frame[1] = 5;  // DLC 5: too short for 127257
  write(t, "attitude_short", short_frame);
}

// fuzz_reassembler record of one frame: [selector][dlc][dt][data]. Selector: PGN choice (0 speed,
// 1 trajectory) | source choice << 3 (0: 0x10, 1: 0x20) | priority << 5.
void add_frame(Bytes& b, unsigned pgn_choice, unsigned source_choice, const usv::hal::CanFrame& f, std::uint8_t dt) {
  b.push_back(static_cast<std::uint8_t>(pgn_choice | (source_choice << 3) | (2u << 5)));
  b.push_back(f.length);
  b.push_back(dt);
  b.insert(b.end(), f.data.begin(), f.data.begin() + f.length);
}

FastPacketFrames frames_of(const SpeedComponents& m, std::uint8_t seq) {
  FastPacketFrames out;
  check(encode(m, Identifier{}, seq, out), "speed components frames");
  return out;
}
FastPacketFrames frames_of(const LeaderTrajectory& m, std::uint8_t seq) {
  FastPacketFrames out;
  check(encode(m, Identifier{}, seq, out), "trajectory frames");
  return out;
}

void reassembler_seeds() {
  const std::string t = "fuzz_reassembler";
  SpeedComponents speed;
  speed.water_longitudinal_mps = 1.5;
  speed.water_transverse_mps = -0.2;
  const FastPacketFrames s0 = frames_of(speed, 0);
  const FastPacketFrames s1 = frames_of(speed, 1);
  const FastPacketFrames tr = frames_of(trajectory(11), 5);
  const FastPacketFrames tr2 = frames_of(trajectory(2), 6);

  Bytes b = {0};  // default timeout
  for (int k = 0; k < s0.count; ++k) add_frame(b, 0, 0, s0.frames[static_cast<std::size_t>(k)], 25);
  for (int k = 0; k < tr.count; ++k) add_frame(b, 1, 0, tr.frames[static_cast<std::size_t>(k)], 1);
  write(t, "speed_then_trajectory", b);

  b = {0};  // two sources interleaved
  for (int k = 0; k < s0.count; ++k) {
    add_frame(b, 0, 0, s0.frames[static_cast<std::size_t>(k)], 1);
    add_frame(b, 0, 1, s1.frames[static_cast<std::size_t>(k)], 1);
  }
  write(t, "interleaved_sources", b);

  b = {0};  // a lost frame, then the next message; a duplicate frame 0
  for (int k = 0; k < tr2.count; ++k) {
    if (k != 1) add_frame(b, 1, 0, tr2.frames[static_cast<std::size_t>(k)], 2);
  }
  add_frame(b, 0, 0, s0.frames[0], 2);
  add_frame(b, 0, 0, s0.frames[0], 0);
  add_frame(b, 0, 0, s0.frames[1], 2);
  write(t, "lost_and_duplicate", b);

  b = {1};  // timeout 0: every message in progress expires on the next push with a later time
  add_frame(b, 0, 0, s0.frames[0], 10);
  add_frame(b, 0, 0, s0.frames[1], 10);
  write(t, "timeout", b);

  b = {0, 0xFF, 20, 1, 0x10, 3};  // an injected 21-byte message (trajectory PGN, source 0x10, seq 3)
  for (int i = 0; i < 21; ++i) b.push_back(static_cast<std::uint8_t>(i * 7));
  add_frame(b, 0, 0, s0.frames[0], 1);
  write(t, "inject", b);
}

// fuzz_qp_solver numbers: tag 0 + int8 = k / 8 (small fractions), tag 0x80 + i: special value i.
void fraction(Bytes& b, double v) {
  b.push_back(0);
  b.push_back(static_cast<std::uint8_t>(static_cast<std::int8_t>(v * 8.0)));
}
void special(Bytes& b, int i) { b.push_back(static_cast<std::uint8_t>(0x80 | i)); }
constexpr int kSpecialInf = 3, kSpecialMinusInf = 4;

void qp_solver_seeds() {
  const std::string t = "fuzz_qp_solver";
  // <4, 3>, symmetric H from the lower triangle (2 on the diagonal, 0.5 off), box bounds, dense rows.
  Bytes b = {0, 0x04, 0};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j <= i; ++j) fraction(b, i == j ? 2.0 : 0.5);
  for (double g : {-2.0, -5.0, 1.0, 0.5}) fraction(b, g);
  for (int i = 0; i < 4; ++i) {
    fraction(b, -1.0);
    if (i == 1) {
      special(b, kSpecialInf);
    } else {
      fraction(b, 1.5);
    }
  }
  for (int r = 0; r < 3; ++r) {
    for (int j = 0; j < 4; ++j) fraction(b, (r + j) % 3 == 0 ? 1.0 : -0.5);
    special(b, kSpecialMinusInf);
    fraction(b, 1.0 + r);
  }
  write(t, "dense_4x3", b);

  // <8, 6>, H = L L' + diag, cumulative rows (the MPC structure), warm start, re-solve.
  b = {1, 0x01 | 0x04 | 0x08 | 0x10 | 0x20, 0};
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j <= i; ++j) fraction(b, i == j ? 1.0 : 0.125 * ((i + j) % 3));
  for (int i = 0; i < 8; ++i) fraction(b, 0.5);
  for (int i = 0; i < 8; ++i) fraction(b, -3.0 + 0.5 * i);
  for (int i = 0; i < 8; ++i) {
    fraction(b, -1.0);
    fraction(b, 1.0);
  }
  for (int r = 0; r < 6; ++r) {
    b.push_back(static_cast<std::uint8_t>((r == 0 ? 0 : r) | ((r % 3) << 3)));  // parent r - 1, unit r % 3
    fraction(b, -2.0);
    fraction(b, 2.0);
  }
  for (int i = 0; i < 14; ++i) b.push_back(i % 5 == 0 ? 2 : 0);  // warm: a few upper sides
  write(t, "cumulative_8x6_warm", b);

  // <4, 3> diagonal H with an infeasible pair of rows and a small iteration cap.
  b = {0, 0x02, 1, 5};
  for (int i = 0; i < 4; ++i) fraction(b, 1.0 + i);
  for (int i = 0; i < 4; ++i) fraction(b, 1.0);
  for (int i = 0; i < 8; ++i) special(b, i % 2 == 0 ? kSpecialMinusInf : kSpecialInf);
  for (int r = 0; r < 3; ++r) {
    for (int j = 0; j < 4; ++j) fraction(b, 1.0);
    fraction(b, r == 0 ? 2.0 : -3.0);
    fraction(b, r == 0 ? 3.0 : -2.5);
  }
  write(t, "infeasible_4x3", b);
}

void append_int32(Bytes& b, std::int32_t v) {
  const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
  b.insert(b.end(), p, p + 4);
}
void append_double(Bytes& b, double v) {
  const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
  b.insert(b.end(), p, p + 8);
}

void qpseq_seed() {
  // QPSEQv1 (shared/data/qp/README.md): n = 2, m = 3 (ms = 2 bounds, 1 row), T = 2.
  Bytes b = {'Q', 'P', 'S', 'E', 'Q', 'v', '1', 0};
  for (std::int32_t v : {2, 3, 2, 2, 1, 2, 1, 0}) append_int32(b, v);
  for (double v : {1.0, 0.0, 0.0}) append_double(b, v);
  for (std::int32_t v : {0, 0, 0, 7}) append_int32(b, v);
  for (int t = 0; t < 2; ++t) {
    for (double v : {2.0, 0.0, 0.0, 2.0}) append_double(b, v);    // H
    for (double v : {-2.0, -5.0 + t}) append_double(b, v);        // f
    for (double v : {1.0, 1.0}) append_double(b, v);              // A (one row)
    for (double v : {1.0, 1.5, 2.0}) append_double(b, v);         // bu
    for (double v : {0.0, 0.0, -1e30}) append_double(b, v);       // bl
    for (double v : {0.5, 1.5}) append_double(b, v);              // xsol
    for (double v : {-6.75, 3.0, 1.0}) append_double(b, v);       // fsol, nact, exitflag
  }
  write("fuzz_qp_reader", "tiny.qpseq", b);
}

// fuzz_link_receiver: datagrams of the fuzz key (fuzz_link_support.hpp), fleet 7.
usv::link::LeaderTrajectory link_trajectory(int count) {
  usv::link::LeaderTrajectory t;
  t.time_s = 321.5;
  t.stride_steps = 4;
  t.count = count;
  for (int i = 0; i < count; ++i) {
    usv::link::TrajectoryPoint& p = t.points[static_cast<std::size_t>(i)];
    p = {100.0 + 0.5 * i, -40.0 + 0.1 * i, 1.2, 0.25, 0.01 * i, -0.02, 0.2 + 0.03 * i, 0.015, -0.001};
  }
  return t;
}
usv::link::StateBeacon link_beacon(int count, usv::link::VesselMode mode) {
  usv::link::StateBeacon b;
  b.x_m = 95.25;
  b.y_m = -35.5;
  b.vx_mps = 1.1;
  b.vy_mps = 0.2;
  b.heading_rad = 0.18;
  b.mode = mode;
  b.stride_s = 0.1;
  b.count = count;
  for (int i = 0; i < count; ++i) b.points[static_cast<std::size_t>(i)] = {95.25 + 0.11 * (i + 1), -35.5 + 0.02 * (i + 1)};
  return b;
}
template <typename Msg>
Bytes link_datagram(std::uint8_t sender, std::uint64_t sequence, std::int64_t send_ns, const Msg& msg) {
  const auto key_bytes = usv::fuzz::link_fuzz_key();
  const usv::link::FleetKey key(key_bytes.data());
  usv::link::LinkSender s(key, usv::link::SenderConfig{7, sender}, sequence);
  Bytes out(usv::link::kMaxDatagramBytes);
  std::size_t n = 0;
  if (s.build(msg, send_ns, out.data(), out.size(), n) != usv::link::EncodeStatus::kOk) {
    std::fprintf(stderr, "fuzz_make_seeds: building a link datagram failed\n");
    std::exit(1);
  }
  out.resize(n);
  return out;
}

void link_seeds() {
  using usv::fuzz::append_link_record;
  using usv::link::VesselMode;
  const std::string t = "fuzz_link_receiver";
  const std::int64_t now = usv::fuzz::kLinkFuzzStartNs;
  const std::int64_t tick = usv::fuzz::kLinkFuzzTickNs;
  Bytes b = {0};
  append_link_record(b, 0, 0, link_datagram(0, 1, now - 20'000'000, link_trajectory(11)));
  write(t, "trajectory_11", b);
  b = {0};
  append_link_record(b, 0, 0, link_datagram(0, 1, now, link_trajectory(0)));
  append_link_record(b, 0, 1, link_datagram(2, 1, now, link_beacon(0, VesselMode::kTracking)));
  write(t, "empty_messages", b);
  b = {0};
  append_link_record(b, 0, 0, link_datagram(2, 7, now - 5'000'000, link_beacon(21, VesselMode::kDegraded)));
  write(t, "beacon_21", b);
  // Vessel 1 of 3 hears: leader trajectory, a beacon, a replay, reordered beacons, its own id, a
  // trajectory from a follower, a stale beacon and one from the future.
  b = {0};
  const Bytes first = link_datagram(0, 100, now, link_trajectory(5));
  append_link_record(b, 0, 0, first);
  append_link_record(b, 0, 10, link_datagram(2, 50, now + 10 * tick, link_beacon(3, VesselMode::kTracking)));
  append_link_record(b, 0, 0, first);
  append_link_record(b, 0, 1, link_datagram(2, 53, now + 11 * tick, link_beacon(3, VesselMode::kTracking)));
  append_link_record(b, 0, 0, link_datagram(2, 52, now + 11 * tick, link_beacon(3, VesselMode::kTracking)));
  append_link_record(b, usv::fuzz::kLinkTwice, 0, link_datagram(2, 51, now + 11 * tick, link_beacon(3, VesselMode::kFailsafe)));
  append_link_record(b, 0, 0, link_datagram(1, 9, now + 11 * tick, link_beacon(2, VesselMode::kTracking)));
  append_link_record(b, 0, 0, link_datagram(2, 54, now + 11 * tick, link_trajectory(2)));
  append_link_record(b, 0, 200, link_datagram(0, 101, now + 11 * tick, link_beacon(1, VesselMode::kTracking)));
  append_link_record(b, 0, 0, link_datagram(0, 102, now + 250 * tick, link_beacon(1, VesselMode::kTracking)));
  write(t, "mixed_fleet", b);
  // A beacon with mode 3 re-signed by the target: malformed after the MAC.
  Bytes bad = link_datagram(2, 60, now, link_beacon(4, VesselMode::kTracking));
  bad[usv::link::kHeaderBytes + 14] = 3;
  b = {0};
  append_link_record(b, usv::fuzz::kLinkResign, 0, bad);
  write(t, "resigned_bad_mode", b);
  // A nine-vessel fleet (config byte 6): vessel 8 heard from, the receiver is vessel 1.
  b = {6};
  append_link_record(b, 0, 0, link_datagram(8, 1, now, link_beacon(21, VesselMode::kTracking)));
  append_link_record(b, 0, 0, link_datagram(0, 2, now, link_trajectory(11)));
  write(t, "nine_vessels", b);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_seeds CORPUS_ROOT   (e.g. tests/fuzz/corpus)\n");
    return 2;
  }
  g_root = argv[1];
  can_decoder_seeds();
  reassembler_seeds();
  qp_solver_seeds();
  qpseq_seed();
  if (usv::link::init_crypto() != usv::link::CryptoStatus::kOk) {
    std::fprintf(stderr, "fuzz_make_seeds: sodium_init failed\n");
    return 1;
  }
  link_seeds();
  return 0;
}
