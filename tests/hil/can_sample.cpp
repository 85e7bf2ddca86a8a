// Writes, in `candump -L` form on stdout, frames of our own encoder for the canboat check of
// tests/hil/check_hil.py (`canboat-sample`, CTest hil_canboat_sample): one message of each
// proprietary PGN (0xFF10 roll rate, 0xFF11 force command, 0xFF12 controller status, the
// fast-packet 0x1FF10 leader trajectory, 3 points), a 128006 thruster order with a 0.5 s command
// timeout and a 126992 system time (2024-03-01 12:34:56.789 UTC, GPS), from the addresses the HIL
// run uses (controller 0x10, sensors 0x20). Exit 1 if an encoding fails.
#include <cstdio>

#include "can/codec.hpp"
#include "can/identifier.hpp"
#include "can/pgn.hpp"

namespace {

using namespace usv::can;

int g_line = 0;

void print(const usv::hal::CanFrame& f) {
  // candump -L: (seconds.microseconds) interface ID#DATA, 29-bit id as 8 hex digits.
  std::printf("(1700000000.%06d) vcan0 %08X#", 1000 * g_line++, static_cast<unsigned>(f.id));
  for (unsigned i = 0; i < f.length; ++i) std::printf("%02X", static_cast<unsigned>(f.data[i]));
  std::printf("\n");
}

bool single(CodecStatus s, const usv::hal::CanFrame& f, const char* what) {
  if (s != CodecStatus::kOk) {
    std::fprintf(stderr, "can_sample: encoding %s failed: %s\n", what, to_string(s));
    return false;
  }
  print(f);
  return true;
}

Identifier from(std::uint8_t source) {
  Identifier id;
  id.priority = 2;
  id.source = source;
  id.destination = 255;
  return id;
}

}  // namespace

int main() {
  usv::hal::CanFrame f;
  bool ok = single(encode(RollRate{3, -0.3}, from(0x20), f), f, "roll rate");
  ok = single(encode(ForceCommand{17, 25.0, -1.5, 3.25}, from(0x10), f), f, "force command") && ok;
  ControllerStatus st;
  st.mode = ControllerMode::kTracking;
  st.solver_iterations = 14;
  st.step_time_s = 0.0021;
  Identifier status_id = from(0x10);
  status_id.priority = default_priority(kPgnControllerStatus);
  ok = single(encode(st, status_id, f), f, "controller status") && ok;
  ThrusterControl thr;
  thr.sid = 7;
  thr.direction = 1;
  thr.power_enable = true;
  thr.speed_percent = 64.0;
  thr.command_timeout_s = 0.5;
  thr.azimuth_rad = 1.5;
  ok = single(encode(thr, from(0x10), f), f, "thruster control") && ok;
  SystemTime time;
  time.sid = 7;
  time.source = kTimeSourceGps;
  ok = system_time_from_unix_ns(1'709'296'496'789'012'345, time) == CodecStatus::kOk && ok;
  Identifier time_id = from(0x20);
  time_id.priority = default_priority(kPgnSystemTime);
  ok = single(encode(time, time_id, f), f, "system time") && ok;

  LeaderTrajectory t;
  t.time_ms = 123456;
  t.stride_steps = 2;
  t.count = 3;
  for (int i = 0; i < 3; ++i) {
    TrajectoryPoint& p = t.points[static_cast<std::size_t>(i)];
    p.x_m = 10.0 + 0.16 * i;
    p.y_m = 4.0 + 0.064 * i;
    p.vx_mps = 0.8;
    p.vy_mps = 0.32;
    p.heading_rad = 0.38 + 0.6 * i;
  }
  Identifier trajectory_id = from(0x10);
  trajectory_id.priority = default_priority(kPgnLeaderTrajectory);
  FastPacketFrames frames;
  const CodecStatus s = encode(t, trajectory_id, 1, frames);
  if (s != CodecStatus::kOk) {
    std::fprintf(stderr, "can_sample: encoding the trajectory failed: %s\n", to_string(s));
    return 1;
  }
  for (std::uint8_t i = 0; i < frames.count; ++i) print(frames.frames[i]);
  return ok ? 0 : 1;
}
