#pragma once
/// Desired states and inputs over the horizon from a desired path (Eq. 10-12).
#include <array>

#include "formation/desired_state.hpp"
#include "mpc/qih_mpc.hpp"

namespace usv::ctl {

/// Advances the persistent generator `gen` to path[0] (or resets it on the first step), then
/// fills the rest of the horizon from a copy, so the generator moves one period per call.
template <int Np>
void build_reference(DesiredStateGenerator& gen, bool first, const std::array<PathKinematics, Np + 1>& path,
                     const Disturbance& d_hat, double heading_hint_rad, double period_s, mpc::MpcReference<Np>& ref,
                     std::array<double, Np + 1>* yaw_accel = nullptr) {
  const DesiredState& now = first ? gen.reset(path[0], d_hat, heading_hint_rad) : gen.advance(path[0], d_hat, period_s);
  ref.chi[0] = now.chi;
  ref.tau[0] = now.tau;
  if (yaw_accel != nullptr) (*yaw_accel)[0] = now.yaw_accel_radps2;
  DesiredStateGenerator ahead = gen;
  for (int s = 1; s <= Np; ++s) {
    const DesiredState& d = ahead.advance(path[s], d_hat, period_s);
    ref.chi[s] = d.chi;
    ref.tau[s] = d.tau;
    if (yaw_accel != nullptr) (*yaw_accel)[s] = d.yaw_accel_radps2;
  }
}

}  // namespace usv::ctl
