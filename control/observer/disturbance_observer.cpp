#include "observer/disturbance_observer.hpp"

#include <cmath>

#include "model/vessel_model.hpp"

namespace usv {

namespace {
double sig(double w, double exponent) {
  const double magnitude = std::pow(std::abs(w), exponent);
  return w > 0.0 ? magnitude : (w < 0.0 ? -magnitude : 0.0);
}
}  // namespace

DisturbanceObserver::DisturbanceObserver(const VesselParams& params, const ObserverGains& gains)
    : params_(params), gains_(gains), inertia_(inertia_diagonal(params)) {}

void DisturbanceObserver::reset(const State& chi) {
  nu_hat_ = chi.segment<4>(kU);
  previous_ = chi;
  integral_.setZero();
  integral_rate_.setZero();
  d_hat_.setZero();
}

void DisturbanceObserver::hold(const State& chi) {
  if (!chi.allFinite()) {
    ++rejected_;
    return;
  }
  nu_hat_ = chi.segment<4>(kU);
  previous_ = chi;
  integral_ = d_hat_;
  integral_rate_.setZero();
}

const Disturbance& DisturbanceObserver::update(const State& chi, const Input& tau, double dt_s) {
  if (!chi.allFinite() || !tau.allFinite() || !(dt_s > 0.0)) {
    ++rejected_;
    return d_hat_;
  }
  // Trapezoidal in the measured forces (the state is known at both ends of the step), explicit
  // in the estimate: the roll mode is fast (5.8 rad/s) and a one-sided force would be read as a
  // disturbance.
  const Disturbance forces = 0.5 * (kinetic_forces(params_, previous_, tau) + kinetic_forces(params_, chi, tau));
  nu_hat_ += dt_s * (forces + d_hat_).cwiseQuotient(inertia_);
  integral_ += dt_s * integral_rate_;
  previous_ = chi;
  const double delta2 = 2.0 * gains_.delta1 - 1.0;
  const Disturbance w = inertia_.cwiseProduct(chi.segment<4>(kU) - nu_hat_);
  for (int i = 0; i < kDisturbanceDim; ++i) {
    d_hat_[i] = gains_.lambda1[i] * sig(w[i], gains_.delta1) + integral_[i];
    integral_rate_[i] = gains_.lambda2[i] * sig(w[i], delta2);
  }
  return d_hat_;
}

}  // namespace usv
