#pragma once
#include "model/vessel_params.hpp"
#include "model/vessel_types.hpp"

namespace usv {

/// Gains of the finite-time disturbance observer (paper.md section 5, Table 2).
struct ObserverGains {
  Disturbance lambda1 = Disturbance(1.0, 0.8, 1.0, 1.0);  ///< per channel [u, v, p, r]
  Disturbance lambda2 = Disturbance(1.0, 0.8, 1.0, 1.0);
  double delta1 = 0.9;  ///< 0.5 <= delta1 < 1; delta2 = 2 delta1 - 1
};

/// Finite-time disturbance observer of Eq. 20-23:
///   M nu_hat' = F(nu, tau) + d_hat,  w = M (nu - nu_hat),
///   d_hat = lambda1 sig^delta1(w) + z,  z' = lambda2 sig^delta2(w),
/// with F the model's kinetic forces at the measured velocities (including the roll restoring
/// moment) and sig^a(w) = |w|^a sign(w) elementwise. Discretization (docs/mpc.md): each update
/// closes one step of length dt: nu_hat and z advance with the estimate and w of the step's
/// start (explicit Euler) and the mean of F at the measured states of both ends (trapezoid);
/// then w and d_hat are formed at the latest measurement. Non-finite input is rejected and counted.
class DisturbanceObserver {
 public:
  DisturbanceObserver(const VesselParams& params, const ObserverGains& gains);

  /// Starts with nu_hat = the measured velocities and zero estimate; chi is the first measurement.
  void reset(const State& chi);

  /// Closes a step of dt_s: chi is the measurement at its end, tau the input applied during it.
  /// Returns the updated estimate.
  const Disturbance& update(const State& chi, const Input& tau, double dt_s);

  /// Holds the estimate through an interval without velocity measurements (e.g. while the onboard
  /// estimator dead-reckons, docs/estimation.md): re-anchors the observer at chi (nu_hat = its
  /// velocities, so w = 0, and z = d_hat) without changing d_hat. Updating on velocities that are
  /// only the model's prediction would integrate a frozen w into a ramp. The next update()
  /// closes a step that starts at chi. Non-finite chi is rejected and counted.
  void hold(const State& chi);

  /// Current estimate d_hat (N, N, N m, N m).
  const Disturbance& estimate() const { return d_hat_; }

  /// Updates skipped because of a non-finite input.
  int rejected_updates() const { return rejected_; }

 private:
  VesselParams params_;
  ObserverGains gains_;
  Disturbance inertia_;                          ///< [m11, m22, m33, m44]
  Disturbance nu_hat_ = Disturbance::Zero();     ///< observer velocities [u, v, p, r]
  State previous_ = State::Zero();               ///< measurement at the start of the step
  Disturbance integral_ = Disturbance::Zero();   ///< z
  Disturbance integral_rate_ = Disturbance::Zero();  ///< z' at the last measurement
  Disturbance d_hat_ = Disturbance::Zero();
  int rejected_ = 0;
};

}  // namespace usv
