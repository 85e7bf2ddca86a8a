// The NMEA 2000 codec of hal/can (docs/can.md): encode and decode of every message, fast-packet
// framing, and the reassembly of the leader's 31-frame trajectory (11 points).
//   BM_CAN_Encode<Msg> / BM_CAN_Decode<Msg>    one single-frame message
//   BM_CAN_EncodeFast<Msg>                      payload + fast-packet frames (SpeedComponents: 5, trajectory: 31)
//   BM_CAN_DecodeFast<Msg>                      payload decode of a reassembled message
//   BM_CAN_ReassembleTrajectory                 push the 31 frames of one trajectory, to completion
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <string>

#include "can/codec.hpp"
#include "can/pgn.hpp"
#include "can/reassembler.hpp"

namespace {

using namespace usv::can;

Identifier id_of(std::uint32_t pgn) {
  Identifier id;
  id.priority = default_priority(pgn);
  id.pgn = pgn;
  id.source = 0x10;
  return id;
}

template <class Msg>
Msg sample();
template <>
PositionRapid sample() {
  PositionRapid m;
  m.latitude_deg = 59.80012;
  m.longitude_deg = 10.60034;
  return m;
}
template <>
Attitude sample() {
  Attitude m;
  m.sid = 7;
  m.yaw_rad = 1.2;
  m.roll_rad = -0.05;
  return m;
}
template <>
RateOfTurn sample() {
  RateOfTurn m;
  m.sid = 7;
  m.rate_radps = 0.03;
  return m;
}
template <>
RollRate sample() {
  RollRate m;
  m.sid = 7;
  m.roll_rate_radps = -0.1;
  return m;
}
template <>
ForceCommand sample() {
  ForceCommand m;
  m.sequence = 5;
  m.tau_u_n = 12.5;
  m.tau_p_nm = -0.4;
  m.tau_r_nm = 1.3;
  return m;
}
template <>
RudderOrder sample() {
  RudderOrder m;
  m.angle_order_rad = 0.2;
  m.position_rad = 0.18;
  return m;
}
template <>
ThrusterControl sample() {
  ThrusterControl m;
  m.sid = 7;
  m.direction = 1;
  m.power_enable = true;
  m.speed_percent = 40.0;
  m.command_timeout_s = 0.2;
  m.azimuth_rad = 0.0;
  return m;
}
template <>
ControllerStatus sample() {
  ControllerStatus m;
  m.mode = ControllerMode::kTracking;
  m.solver_iterations = 3;
  m.step_time_s = 0.00004;
  m.overrun_count = 2;
  return m;
}
template <>
SpeedComponents sample() {
  SpeedComponents m;
  m.water_longitudinal_mps = 0.8;
  m.water_transverse_mps = 0.05;
  m.ground_longitudinal_mps = 0.8;
  m.ground_transverse_mps = 0.05;
  return m;
}
template <>
LeaderTrajectory sample() {
  LeaderTrajectory m;
  m.time_ms = 12300;
  m.stride_steps = 2;
  m.count = kTrajectoryMaxPoints;
  for (int i = 0; i < m.count; ++i) {
    const double t = 0.2 * i;
    TrajectoryPoint& p = m.points[static_cast<std::size_t>(i)];
    p.x_m = 9.0 + 0.75 * t;
    p.y_m = 10.0 + 5.0 * std::sin(0.075 * t);
    p.vx_mps = 0.75;
    p.vy_mps = 0.375 * std::cos(0.075 * t);
    p.ax_mps2 = 0.0;
    p.ay_mps2 = -0.028 * std::sin(0.075 * t);
    p.heading_rad = 0.46;
    p.heading_rate_radps = -0.01;
    p.heading_accel_radps2 = 0.001;
  }
  return m;
}

template <class Msg>
void BM_CAN_Encode(benchmark::State& state, std::uint32_t pgn) {
  Msg m = sample<Msg>();
  const Identifier id = id_of(pgn);
  usv::hal::CanFrame frame;
  for (auto _ : state) {
    benchmark::DoNotOptimize(m);
    const CodecStatus st = encode(m, id, frame);
    benchmark::DoNotOptimize(st);
    benchmark::DoNotOptimize(frame);
  }
}

template <class Msg>
void BM_CAN_Decode(benchmark::State& state, std::uint32_t pgn) {
  usv::hal::CanFrame frame;
  if (encode(sample<Msg>(), id_of(pgn), frame) != CodecStatus::kOk) {
    state.SkipWithError("encode failed");
    return;
  }
  Msg m;
  for (auto _ : state) {
    benchmark::DoNotOptimize(frame);
    const CodecStatus st = decode(frame.data.data(), frame.length, m);
    benchmark::DoNotOptimize(st);
    benchmark::DoNotOptimize(m);
  }
}

template <class Msg>
void BM_CAN_EncodeFast(benchmark::State& state, std::uint32_t pgn) {
  Msg m = sample<Msg>();
  const Identifier id = id_of(pgn);
  FastPacketFrames frames;
  std::uint8_t sequence = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(m);
    const CodecStatus st = encode(m, id, static_cast<std::uint8_t>(sequence++ & 7u), frames);
    benchmark::DoNotOptimize(st);
    benchmark::DoNotOptimize(frames);
  }
  state.counters["frames"] = frames.count;
}

template <class Msg>
void BM_CAN_DecodeFast(benchmark::State& state) {
  std::uint8_t payload[kFastPacketMaxBytes];
  std::size_t length = 0;
  if (encode_payload(sample<Msg>(), payload, length) != CodecStatus::kOk) {
    state.SkipWithError("encode failed");
    return;
  }
  Msg m;
  for (auto _ : state) {
    benchmark::DoNotOptimize(payload);
    const CodecStatus st = decode(payload, length, m);
    benchmark::DoNotOptimize(st);
    benchmark::DoNotOptimize(m);
  }
  state.counters["bytes"] = static_cast<double>(length);
}

void BM_CAN_ReassembleTrajectory(benchmark::State& state) {
  std::array<FastPacketFrames, 8> sequences;  // one per sequence number, as the leader sends them
  for (std::uint8_t s = 0; s < sequences.size(); ++s) {
    if (encode(sample<LeaderTrajectory>(), id_of(kPgnLeaderTrajectory), s, sequences[s]) != CodecStatus::kOk) {
      state.SkipWithError("encode failed");
      return;
    }
  }
  FastPacketReassembler reassembler;
  std::int64_t t_ns = 0;
  std::size_t s = 0;
  long completed = 0;
  for (auto _ : state) {
    const FastPacketFrames& f = sequences[s];
    s = (s + 1) & 7u;
    FastPacketReassembler::Completed done{};
    for (std::uint8_t i = 0; i < f.count; ++i) {
      if (reassembler.push(f.frames[i], t_ns, done) == CodecStatus::kOk) ++completed;
    }
    benchmark::DoNotOptimize(done);
    t_ns += 100'000'000;
  }
  state.counters["frames"] = sequences[0].count;
  state.counters["completed_fraction"] = static_cast<double>(completed) / static_cast<double>(state.iterations());
}

template <class Msg>
void register_single(const std::string& name, std::uint32_t pgn) {
  benchmark::RegisterBenchmark(("BM_CAN_Encode/" + name).c_str(), BM_CAN_Encode<Msg>, pgn)->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark(("BM_CAN_Decode/" + name).c_str(), BM_CAN_Decode<Msg>, pgn)->Unit(benchmark::kNanosecond);
}

template <class Msg>
void register_fast(const std::string& name, std::uint32_t pgn) {
  benchmark::RegisterBenchmark(("BM_CAN_EncodeFast/" + name).c_str(), BM_CAN_EncodeFast<Msg>, pgn)
      ->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark(("BM_CAN_DecodeFast/" + name).c_str(), BM_CAN_DecodeFast<Msg>)
      ->Unit(benchmark::kNanosecond);
}

[[maybe_unused]] const bool kRegistered = [] {
  register_single<PositionRapid>("PositionRapid", kPgnPositionRapid);
  register_single<Attitude>("Attitude", kPgnAttitude);
  register_single<RateOfTurn>("RateOfTurn", kPgnRateOfTurn);
  register_single<RollRate>("RollRate", kPgnRollRate);
  register_single<ForceCommand>("ForceCommand", kPgnForceCommand);
  register_single<RudderOrder>("RudderOrder", kPgnRudder);
  register_single<ThrusterControl>("ThrusterControl", kPgnThrusterControl);
  register_single<ControllerStatus>("ControllerStatus", kPgnControllerStatus);
  register_fast<SpeedComponents>("SpeedComponents", kPgnSpeedComponents);
  register_fast<LeaderTrajectory>("LeaderTrajectory", kPgnLeaderTrajectory);
  return true;
}();

BENCHMARK(BM_CAN_ReassembleTrajectory)->Unit(benchmark::kNanosecond);

}  // namespace
