#include "estimation/process_model.hpp"

#include "model/vessel_model.hpp"

namespace usv::est {

namespace {

Disturbance held(const void* context, double /*t_s*/) { return *static_cast<const Disturbance*>(context); }

}  // namespace

EkfVector ekf_dynamics(const VesselParams& q, const EkfVector& s, const Input& tau, const Disturbance& d_hat) {
  EkfVector f = EkfVector::Zero();
  f.head<kStateDim>() = vessel_dynamics(q, s.head<kStateDim>(), tau, d_hat);
  return f;
}

EkfMatrix ekf_jacobian(const VesselParams& q, const EkfVector& s) {
  EkfMatrix a = EkfMatrix::Zero();
  a.topLeftCorner<kStateDim, kStateDim>() = vessel_state_jacobian(q, s.head<kStateDim>());
  return a;
}

EkfVector process_noise_intensity(const VesselParams& q, const ProcessNoise& noise) {
  EkfVector qc = EkfVector::Zero();
  qc[kX] = noise.position_psd_m2ps;
  qc[kY] = noise.position_psd_m2ps;
  qc[kU] = noise.surge_force_psd_n2s / (q.m11() * q.m11());
  qc[kV] = noise.sway_force_psd_n2s / (q.m22() * q.m22());
  qc[kP] = noise.roll_moment_psd_n2m2s / (q.m33() * q.m33());
  qc[kR] = noise.yaw_moment_psd_n2m2s / (q.m44() * q.m44());
  qc[kBiasP] = noise.roll_gyro_bias_psd_rad2ps3;
  qc[kBiasR] = noise.yaw_gyro_bias_psd_rad2ps3;
  return qc;
}

State propagate_mean(const VesselParams& q, const State& chi, const Input& tau, const Disturbance& d_hat,
                     double dt_s) {
  DisturbanceSource source;
  source.evaluate = &held;
  source.context = &d_hat;
  return rk4_step(q, chi, tau, source, 0.0, dt_s);
}

void propagate(const VesselParams& q, const EkfVector& qc, const Input& tau, const Disturbance& d_hat, double dt_s,
               EkfVector& s, EkfMatrix& p) {
  const EkfMatrix a = ekf_jacobian(q, s);
  const EkfMatrix a_dt = a * dt_s;
  // Phi = I + A dt (I + A dt / 2 (I + A dt / 3)): third order (Horner).
  EkfMatrix inner = EkfMatrix::Identity() + a_dt / 3.0;
  EkfMatrix middle = EkfMatrix::Identity();
  middle.noalias() += 0.5 * a_dt.lazyProduct(inner);
  EkfMatrix phi = EkfMatrix::Identity();
  phi.noalias() += a_dt.lazyProduct(middle);
  // A Qc: Qc is diagonal, so a column scaling.
  const EkfMatrix a_qc = a * qc.asDiagonal();
  EkfMatrix qd = (dt_s * dt_s * 0.5) * (a_qc + a_qc.transpose());
  qd.diagonal() += dt_s * qc;
  // Third order: (A^2 Qc + 2 A Qc A' + Qc A'^2) dt^3 / 6; Qc A'^2 = (A^2 Qc)'.
  const EkfMatrix a2_qc = a.lazyProduct(a_qc);
  const EkfMatrix a_qc_at = a_qc.lazyProduct(a.transpose());
  qd.noalias() += (dt_s * dt_s * dt_s / 6.0) * (a2_qc + a2_qc.transpose() + 2.0 * a_qc_at);
  const EkfMatrix phi_p = phi.lazyProduct(p);
  EkfMatrix next = qd;
  next.noalias() += phi_p.lazyProduct(phi.transpose());
  p = 0.5 * (next + next.transpose());
  s.head<kStateDim>() = propagate_mean(q, s.head<kStateDim>(), tau, d_hat, dt_s);
}

}  // namespace usv::est
