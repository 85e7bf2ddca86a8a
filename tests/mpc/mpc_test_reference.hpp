#pragma once
/// The desired trajectory over an MPC horizon along a leader path, for the MPC tests.
#include "formation/desired_state.hpp"
#include "formation/leader_path.hpp"
#include "mpc/qih_mpc.hpp"

namespace usv::mpc::test {

/// chi_d, tau_d at t0, t0 + h, ..., t0 + Np h from the desired-state generator (no disturbance).
template <int Np>
MpcReference<Np> reference_along(const LeaderPath& path, double t0, double h = 0.1) {
  const VesselParams params;
  DesiredStateGenerator gen(params);
  MpcReference<Np> ref;
  const DesiredState& d0 = gen.reset(evaluate_path(path, t0), Disturbance::Zero(), 0.4);
  ref.chi[0] = d0.chi;
  ref.tau[0] = d0.tau;
  for (int s = 1; s <= Np; ++s) {
    const DesiredState& d = gen.advance(evaluate_path(path, t0 + h * s), Disturbance::Zero(), h);
    ref.chi[static_cast<std::size_t>(s)] = d.chi;
    ref.tau[static_cast<std::size_t>(s)] = d.tau;
  }
  return ref;
}

}  // namespace usv::mpc::test
