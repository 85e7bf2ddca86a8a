#pragma once

namespace usv {

/// Second-order tracking differentiator that smooths the leader's assumed heading
/// (paper.md section 3, Eq. 7-8), discretized with forward Euler at step h:
///   psi_bar(s+1) = psi_bar(s) + h r_bar(s)
///   r_bar(s+1)   = r_bar(s) + h (-alpha^2 wrap(psi_bar(s) - psi_hat(s)) - 2 alpha r_bar(s))
/// The state is carried across control steps so its output is continuous.
class TrackingDifferentiator {
 public:
  /// Smoothed heading, its rate and its acceleration at the current step.
  struct Output {
    double heading_rad = 0.0;
    double rate_radps = 0.0;
    double accel_radps2 = 0.0;
  };

  /// speed_factor_radps = alpha (> 0), step_s = h (> 0).
  TrackingDifferentiator(double speed_factor_radps, double step_s);

  /// Sets psi_bar and r_bar.
  void reset(double heading_rad, double rate_radps);

  /// The output at the current state, with the acceleration that input heading psi_hat produces.
  Output output(double input_heading_rad) const;

  /// Advances one step of length h with input psi_hat(s). Returns the output at step s (before the update).
  Output step(double input_heading_rad);

  double speed_factor_radps() const { return alpha_radps_; }
  double step_s() const { return step_s_; }

 private:
  double alpha_radps_;
  double step_s_;
  double heading_rad_ = 0.0;
  double rate_radps_ = 0.0;
};

/// Eq. 9: the smoothed heading is used while the leader's (assumed) position is farther than
/// beta_m from its desired position; the raw heading once it is within beta_m.
inline bool use_smoothed_heading(double leader_distance_to_desired_m, double beta_m) {
  return leader_distance_to_desired_m > beta_m;
}

}  // namespace usv
