#pragma once
#include "formation/desired_state.hpp"
#include "formation/input_limits.hpp"
#include "model/vessel_params.hpp"
#include "model/vessel_types.hpp"
#include "pid/pid_gains.hpp"

namespace usv {

/// Method 2: a PID tracker of one vessel's desired state (leader or follower), under the input
/// and increment limits. Structure (docs/pid.md):
///  - surge: along-track error -> speed reference u_d + k_a e_a; speed PI with the inverse-dynamics
///    feed-forward tau_d,u (corrected for the resistance at the reference speed);
///  - yaw: integral line-of-sight heading on the cross-track error around psi_d, heading PD(+I)
///    with the feed-forward tau_d,r;
///  - roll: PID to phi = 0 with the feed-forward tau_d,p.
/// Integrators are frozen while their channel saturates (conditional integration).
class PidTracker {
 public:
  PidTracker(const VesselParams& params, const PidGains& gains, const InputLimits& limits, double period_s);

  /// Clears the integrators.
  void reset();

  /// One control step: the limited input for state chi, previous input tau_prev and desired state.
  Input step(const State& chi, const Input& tau_prev, const DesiredState& desired);

  const PidGains& gains() const { return gains_; }

 private:
  VesselParams params_;
  PidGains gains_;
  InputLimits limits_;
  double period_s_;
  double surge_integral_m_ = 0.0;   ///< integral of the surge-speed error
  double los_integral_m_ = 0.0;     ///< integral line-of-sight state
  double heading_integral_rads_ = 0.0;
  double roll_integral_rads_ = 0.0;
};

}  // namespace usv
