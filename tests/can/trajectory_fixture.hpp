#pragma once
// A full 11-point leader trajectory, seeded, inside every field's range (offsets < 32.7 m).
#include <random>

#include "can/trajectory_messages.hpp"

namespace usv::can::test {

inline LeaderTrajectory make_trajectory(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(-15.0, 15.0), vel(-3.0, 3.0), acc(-1.0, 1.0), head(0.0, 6.28),
      rate(-1.0, 1.0);
  LeaderTrajectory t;
  t.time_ms = 123456789;
  t.stride_steps = 2;
  t.flags = 0x5A;
  t.count = kTrajectoryMaxPoints;
  for (auto& p : t.points) {
    p = {1000.0 + pos(rng), -2000.0 + pos(rng), vel(rng), vel(rng), acc(rng), acc(rng), head(rng), rate(rng), rate(rng)};
  }
  return t;
}

}  // namespace usv::can::test
