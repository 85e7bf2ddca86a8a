#include "model/vessel_model.hpp"

#include <cmath>

namespace usv {


Disturbance inertia_diagonal(const VesselParams& params) {
  return Disturbance(params.m11(), params.m22(), params.m33(), params.m44());
}

Disturbance kinetic_forces(const VesselParams& q, const State& chi, const Input& tau) {
  const double phi = chi[kPhi];
  const double u = chi[kU];
  const double v = chi[kV];
  const double p = chi[kP];
  const double r = chi[kR];
  Disturbance forces;
  forces[kDu] = q.m22() * v * r - (q.x_u_kgps + q.x_uu_kgpm * std::abs(u)) * u + tau[kTauU];
  forces[kDv] = -q.m11() * u * r - (q.y_v_kgps + q.y_vv_kgpm * std::abs(v)) * v;
  forces[kDp] = -(q.k_p_kgm2ps + q.k_pp_kgm2 * std::abs(p)) * p + q.roll_restoring_nm() * std::sin(phi) + tau[kTauP];
  forces[kDr] = (q.m11() - q.m22()) * u * v - (q.n_r_kgm2ps + q.n_rr_kgm2 * std::abs(r)) * r + tau[kTauR];
  return forces;
}

Eigen::Vector2d earth_velocity_mps(const State& chi) {
  const double cps = std::cos(chi[kPsi]);
  const double sps = std::sin(chi[kPsi]);
  const double cph = std::cos(chi[kPhi]);
  return Eigen::Vector2d(chi[kU] * cps - chi[kV] * sps * cph, chi[kU] * sps + chi[kV] * cps * cph);
}

State vessel_dynamics(const VesselParams& q, const State& chi, const Input& tau, const Disturbance& d) {
  const Disturbance forces = kinetic_forces(q, chi, tau) + d;
  const Eigen::Vector2d earth_velocity = earth_velocity_mps(chi);
  State chi_dot;
  chi_dot[kX] = earth_velocity.x();
  chi_dot[kY] = earth_velocity.y();
  chi_dot[kPhi] = chi[kP];
  chi_dot[kPsi] = chi[kR] * std::cos(chi[kPhi]);
  chi_dot[kU] = forces[kDu] / q.m11();
  chi_dot[kV] = forces[kDv] / q.m22();
  chi_dot[kP] = forces[kDp] / q.m33();
  chi_dot[kR] = forces[kDr] / q.m44();
  return chi_dot;
}

StateJacobian vessel_state_jacobian(const VesselParams& q, const State& chi) {
  const double phi = chi[kPhi];
  const double psi = chi[kPsi];
  const double u = chi[kU];
  const double v = chi[kV];
  const double p = chi[kP];
  const double r = chi[kR];
  const double cps = std::cos(psi);
  const double sps = std::sin(psi);
  const double cph = std::cos(phi);
  const double sph = std::sin(phi);
  StateJacobian a = StateJacobian::Zero();
  a(kX, kPhi) = v * sps * sph;
  a(kX, kPsi) = -u * sps - v * cps * cph;
  a(kX, kU) = cps;
  a(kX, kV) = -sps * cph;
  a(kY, kPhi) = -v * cps * sph;
  a(kY, kPsi) = u * cps - v * sps * cph;
  a(kY, kU) = sps;
  a(kY, kV) = cps * cph;
  a(kPhi, kP) = 1.0;
  a(kPsi, kPhi) = -r * sph;
  a(kPsi, kR) = cph;
  // d(|x| x)/dx = 2 |x|.
  a(kU, kU) = -(q.x_u_kgps + 2.0 * q.x_uu_kgpm * std::abs(u)) / q.m11();
  a(kU, kV) = q.m22() * r / q.m11();
  a(kU, kR) = q.m22() * v / q.m11();
  a(kV, kU) = -q.m11() * r / q.m22();
  a(kV, kV) = -(q.y_v_kgps + 2.0 * q.y_vv_kgpm * std::abs(v)) / q.m22();
  a(kV, kR) = -q.m11() * u / q.m22();
  a(kP, kPhi) = q.roll_restoring_nm() * cph / q.m33();
  a(kP, kP) = -(q.k_p_kgm2ps + 2.0 * q.k_pp_kgm2 * std::abs(p)) / q.m33();
  a(kR, kU) = (q.m11() - q.m22()) * v / q.m44();
  a(kR, kV) = (q.m11() - q.m22()) * u / q.m44();
  a(kR, kR) = -(q.n_r_kgm2ps + 2.0 * q.n_rr_kgm2 * std::abs(r)) / q.m44();
  return a;
}

InputJacobian vessel_input_jacobian(const VesselParams& q) {
  InputJacobian b = InputJacobian::Zero();
  b(kU, kTauU) = 1.0 / q.m11();
  b(kP, kTauP) = 1.0 / q.m33();
  b(kR, kTauR) = 1.0 / q.m44();
  return b;
}

State rk4_step(const VesselParams& q, const State& chi, const Input& tau, const DisturbanceSource& disturbance,
               double t_s, double dt_s) {
  const double half = 0.5 * dt_s;
  const Disturbance d_start = disturbance.at(t_s);
  const Disturbance d_mid = disturbance.at(t_s + half);
  const Disturbance d_end = disturbance.at(t_s + dt_s);
  const State k1 = vessel_dynamics(q, chi, tau, d_start);
  const State k2 = vessel_dynamics(q, chi + half * k1, tau, d_mid);
  const State k3 = vessel_dynamics(q, chi + half * k2, tau, d_mid);
  const State k4 = vessel_dynamics(q, chi + dt_s * k3, tau, d_end);
  return chi + (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace usv
