#pragma once
#include "formation/path_kinematics.hpp"
#include "model/vessel_params.hpp"
#include "model/vessel_types.hpp"

namespace usv {

/// Settings of the desired-state construction of paper.md section 2.
struct DesiredStateSettings {
  /// Below this path speed the course is undefined: the heading is held and speeds are zero.
  double min_speed_mps = 0.02;
  /// Largest drift angle |beta_d| the reference may ask for; the sway is clipped beyond it.
  double max_drift_rad = 1.2;
};

/// A full desired state chi_d with the inputs tau_d that keep the vessel on it.
struct DesiredState {
  State chi = State::Zero();             ///< [x_d, y_d, 0, psi_d, u_d, v_d, 0, r_d]
  Input tau = Input::Zero();             ///< inverse dynamics of the actuated DOF
  double course_rad = 0.0;               ///< c_d = atan2(y_d', x_d')
  double course_rate_radps = 0.0;        ///< c_d'
  double sway_rate_mps2 = 0.0;           ///< v_d' along the path
  double yaw_accel_radps2 = 0.0;         ///< r_d'
  bool drift_clipped = false;            ///< the sway was limited by max_drift_rad
  bool standstill = false;               ///< path speed below min_speed_mps
};

/// Steady sway on a path of constant curvature: the root v of
/// 0 = -m11 u r - (Y_v + Y_vv |v|) v + d_v with u = sqrt(U^2 - v^2), |v| <= U sin(max_drift).
/// Bisection with a fixed iteration bound; returns the closer end of the interval when no root exists.
double steady_sway_mps(const VesselParams& q, double speed_mps, double yaw_rate_radps, double d_v_n,
                       double max_drift_rad);

/// The desired state at one path sample for a given desired sway v_d (analytic in the path's
/// velocity, acceleration and jerk; d_hat is held constant). heading_hint_rad picks the branch of
/// psi_d (and is the heading at standstill).
DesiredState desired_state_at(const VesselParams& q, const PathKinematics& path, double sway_mps,
                              const Disturbance& d_hat, double heading_hint_rad, const DesiredStateSettings& settings);

/// Builds desired states along a sampled path, carrying the desired sway as a state so that the
/// reference is a trajectory of the plant on any path (paper.md section 2: on a path of varying
/// curvature the steady formula is not). The sway ODE is stable along the path and is integrated
/// with Heun's method between consecutive samples.
class DesiredStateGenerator {
 public:
  explicit DesiredStateGenerator(const VesselParams& params, const DesiredStateSettings& settings = {});

  /// Starts from the steady sway at this sample (exact on lines and circles).
  const DesiredState& reset(const PathKinematics& path, const Disturbance& d_hat, double heading_hint_rad);

  /// Moves to the next sample, dt_s after the previous one. Returns the desired state there.
  const DesiredState& advance(const PathKinematics& path, const Disturbance& d_hat, double dt_s);

  /// The desired state at the last sample.
  const DesiredState& current() const { return current_; }

  const DesiredStateSettings& settings() const { return settings_; }

  /// True when both generators' states (sway, desired state and inputs) agree to
  /// rel_tol * (1 + |value|) in every component: from here they produce the same references.
  bool agrees_with(const DesiredStateGenerator& other, double rel_tol) const;

 private:
  double clip_sway(double sway_mps, const PathKinematics& path) const;

  VesselParams params_;
  DesiredStateSettings settings_;
  DesiredState current_;
  double sway_mps_ = 0.0;
};

}  // namespace usv
