#include "model/vessel_model.hpp"

#include <cmath>

namespace usv {


Disturbance inertia_diagonal(const VesselParams& params) {
  return Disturbance(params.m11(), params.m22(), params.m33(), params.m44());
}

Disturbance kinetic_forces(const VesselParams& params, const State& chi, const Input& tau) {
  const double phi = chi[kPhi];
  const double u = chi[kU];
  const double v = chi[kV];
  const double p = chi[kP];
  const double r = chi[kR];
  Disturbance forces;
  forces[kDu] = params.m22() * v * r - (params.x_u_kgps + params.x_uu_kgpm * std::abs(u)) * u + tau[kTauU];
  forces[kDv] = -params.m11() * u * r - (params.y_v_kgps + params.y_vv_kgpm * std::abs(v)) * v;
  forces[kDp] = -(params.k_p_kgm2ps + params.k_pp_kgm2 * std::abs(p)) * p + params.roll_restoring_nm() * std::sin(phi) + tau[kTauP];
  forces[kDr] = (params.m11() - params.m22()) * u * v - (params.n_r_kgm2ps + params.n_rr_kgm2 * std::abs(r)) * r + tau[kTauR];
  return forces;
}

Eigen::Vector2d earth_velocity_mps(const State& chi) {
  const double cps = std::cos(chi[kPsi]);
  const double sps = std::sin(chi[kPsi]);
  const double cph = std::cos(chi[kPhi]);
  return Eigen::Vector2d(chi[kU] * cps - chi[kV] * sps * cph, chi[kU] * sps + chi[kV] * cps * cph);
}

State vessel_dynamics(const VesselParams& params, const State& chi, const Input& tau, const Disturbance& d) {
  const Disturbance forces = kinetic_forces(params, chi, tau) + d;
  const Eigen::Vector2d earth_velocity = earth_velocity_mps(chi);
  State chi_dot;
  chi_dot[kX] = earth_velocity.x();
  chi_dot[kY] = earth_velocity.y();
  chi_dot[kPhi] = chi[kP];
  chi_dot[kPsi] = chi[kR] * std::cos(chi[kPhi]);
  chi_dot[kU] = forces[kDu] / params.m11();
  chi_dot[kV] = forces[kDv] / params.m22();
  chi_dot[kP] = forces[kDp] / params.m33();
  chi_dot[kR] = forces[kDr] / params.m44();
  return chi_dot;
}

StateJacobian vessel_state_jacobian(const VesselParams& params, const State& chi) {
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
  a(kU, kU) = -(params.x_u_kgps + 2.0 * params.x_uu_kgpm * std::abs(u)) / params.m11();
  a(kU, kV) = params.m22() * r / params.m11();
  a(kU, kR) = params.m22() * v / params.m11();
  a(kV, kU) = -params.m11() * r / params.m22();
  a(kV, kV) = -(params.y_v_kgps + 2.0 * params.y_vv_kgpm * std::abs(v)) / params.m22();
  a(kV, kR) = -params.m11() * u / params.m22();
  a(kP, kPhi) = params.roll_restoring_nm() * cph / params.m33();
  a(kP, kP) = -(params.k_p_kgm2ps + 2.0 * params.k_pp_kgm2 * std::abs(p)) / params.m33();
  a(kR, kU) = (params.m11() - params.m22()) * v / params.m44();
  a(kR, kV) = (params.m11() - params.m22()) * u / params.m44();
  a(kR, kR) = -(params.n_r_kgm2ps + 2.0 * params.n_rr_kgm2 * std::abs(r)) / params.m44();
  return a;
}

InputJacobian vessel_input_jacobian(const VesselParams& params) {
  InputJacobian b = InputJacobian::Zero();
  b(kU, kTauU) = 1.0 / params.m11();
  b(kP, kTauP) = 1.0 / params.m33();
  b(kR, kTauR) = 1.0 / params.m44();
  return b;
}

State rk4_step(const VesselParams& params, const State& chi, const Input& tau, const DisturbanceSource& disturbance,
               double t_s, double dt_s) {
  const double half = 0.5 * dt_s;
  const Disturbance d_start = disturbance.at(t_s);
  const Disturbance d_mid = disturbance.at(t_s + half);
  const Disturbance d_end = disturbance.at(t_s + dt_s);
  const State k1 = vessel_dynamics(params, chi, tau, d_start);
  const State k2 = vessel_dynamics(params, chi + half * k1, tau, d_mid);
  const State k3 = vessel_dynamics(params, chi + half * k2, tau, d_mid);
  const State k4 = vessel_dynamics(params, chi + dt_s * k3, tau, d_end);
  return chi + (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace usv
