#include "estimation/process_model.hpp"

#include "model/vessel_model.hpp"

namespace usv::est {

namespace {

Disturbance held_input(const void* context, double /*t_s*/) { return *static_cast<const Disturbance*>(context); }

using RowMatrix = SparseEntries<kEkfStateDim>::RowMajorMatrix;

/// Phi m = m + h A (m + h/2 A (m + h/3 A m)).
RowMatrix apply_phi(const SparseEntries<kEkfStateDim>& a, double h, const RowMatrix& m) {
  RowMatrix inner = m;
  a.multiply_add(h / 3.0, m, inner);
  RowMatrix middle = m;
  a.multiply_add(h / 2.0, inner, middle);
  RowMatrix out = m;
  a.multiply_add(h, middle, out);
  return out;
}

}  // namespace

ProcessModel make_process_model(const VesselParams& params, const ProcessNoise& noise) {
  ProcessModel model;
  model.params = params;
  EkfVector& qc = model.qc_running;
  qc[kX] = noise.position_psd_m2ps;
  qc[kY] = noise.position_psd_m2ps;
  qc[kU] = noise.surge_force_psd_n2s / (params.m11() * params.m11());
  qc[kV] = noise.sway_force_psd_n2s / (params.m22() * params.m22());
  qc[kP] = noise.roll_moment_psd_n2m2s / (params.m33() * params.m33());
  qc[kR] = noise.yaw_moment_psd_n2m2s / (params.m44() * params.m44());
  qc[kBiasP] = noise.roll_gyro_bias_psd_rad2ps3;
  qc[kBiasR] = noise.yaw_gyro_bias_psd_rad2ps3;
  model.force_error_decay_ps = 1.0 / noise.force_error_time_s;
  qc[kForceErrorU] = 2.0 * noise.surge_error_sigma_n * noise.surge_error_sigma_n * model.force_error_decay_ps;
  qc[kForceErrorV] = 2.0 * noise.sway_error_sigma_n * noise.sway_error_sigma_n * model.force_error_decay_ps;
  model.gnss_wander_decay_ps = 1.0 / noise.gnss_wander_time_s;
  const double wander_qc = 2.0 * noise.gnss_wander_sigma_m * noise.gnss_wander_sigma_m * model.gnss_wander_decay_ps;
  qc[kGnssWanderX] = wander_qc;
  qc[kGnssWanderY] = wander_qc;
  model.qc_held = qc;
  model.qc_held[kForceErrorU] = noise.surge_held_drift_psd_n2ps;
  model.qc_held[kForceErrorV] = noise.sway_held_drift_psd_n2ps;
  model.qc_held[kP] = noise.roll_moment_held_psd_n2m2s / (params.m33() * params.m33());
  model.qc_held[kR] = noise.yaw_moment_held_psd_n2m2s / (params.m44() * params.m44());
  return model;
}

EkfVector ekf_dynamics(const ProcessModel& model, const EkfVector& s, const Input& tau, const Disturbance& d_hat,
                       bool held) {
  Disturbance d = d_hat;
  d[kDu] += s[kForceErrorU];
  d[kDv] += s[kForceErrorV];
  EkfVector f = EkfVector::Zero();
  f.head<kStateDim>() = vessel_dynamics(model.params, s.head<kStateDim>(), tau, d);
  if (!held) {
    f[kForceErrorU] = -model.force_error_decay_ps * s[kForceErrorU];
    f[kForceErrorV] = -model.force_error_decay_ps * s[kForceErrorV];
  }
  f[kGnssWanderX] = -model.gnss_wander_decay_ps * s[kGnssWanderX];
  f[kGnssWanderY] = -model.gnss_wander_decay_ps * s[kGnssWanderY];
  return f;
}

EkfMatrix ekf_jacobian(const ProcessModel& model, const EkfVector& s, bool held) {
  EkfMatrix a = EkfMatrix::Zero();
  a.topLeftCorner<kStateDim, kStateDim>() = vessel_state_jacobian(model.params, s.head<kStateDim>());
  a(kU, kForceErrorU) = 1.0 / model.params.m11();
  a(kV, kForceErrorV) = 1.0 / model.params.m22();
  if (!held) {
    a(kForceErrorU, kForceErrorU) = -model.force_error_decay_ps;
    a(kForceErrorV, kForceErrorV) = -model.force_error_decay_ps;
  }
  a(kGnssWanderX, kGnssWanderX) = -model.gnss_wander_decay_ps;
  a(kGnssWanderY, kGnssWanderY) = -model.gnss_wander_decay_ps;
  return a;
}

State propagate_mean(const VesselParams& q, const State& chi, const Input& tau, const Disturbance& d_hat,
                     double dt_s) {
  DisturbanceSource source;
  source.evaluate = &held_input;
  source.context = &d_hat;
  return rk4_step(q, chi, tau, source, 0.0, dt_s);
}

void propagate(const ProcessModel& model, bool held, const Input& tau, const Disturbance& d_hat, double dt_s,
               EkfVector& s, EkfMatrix& p) {
  // A's nonzeros from its parts (as ekf_jacobian() assembles them, without the dense 14 x 14).
  SparseEntries<kEkfStateDim> a;
  a.assign(vessel_state_jacobian(model.params, s.head<kStateDim>()));
  a.add(kU, kForceErrorU, 1.0 / model.params.m11());
  a.add(kV, kForceErrorV, 1.0 / model.params.m22());
  if (!held) {
    a.add(kForceErrorU, kForceErrorU, -model.force_error_decay_ps);
    a.add(kForceErrorV, kForceErrorV, -model.force_error_decay_ps);
  }
  a.add(kGnssWanderX, kGnssWanderX, -model.gnss_wander_decay_ps);
  a.add(kGnssWanderY, kGnssWanderY, -model.gnss_wander_decay_ps);
  const EkfVector half_qd = (0.5 * dt_s) * (held ? model.qc_held : model.qc_running);
  // Phi (P + Qc h / 2) Phi' = (Phi (Phi M)')' with M symmetric, so M's row-major copy is M.
  RowMatrix m = p;
  m.diagonal() += half_qd;
  const RowMatrix phi_m = apply_phi(a, dt_s, m);
  const RowMatrix phi_m_phi_t = apply_phi(a, dt_s, RowMatrix(phi_m.transpose()));  // its transpose
  p = 0.5 * (phi_m_phi_t + phi_m_phi_t.transpose());
  p.diagonal() += half_qd;
  s.head<kStateDim>() = propagate_mean(model.params, s.head<kStateDim>(), tau, d_hat, dt_s);
}

void propagate_correction(const SparseEntries<kStateDim>& a, double dt_s, State& delta) {
  State inner = delta;
  a.multiply_add(dt_s / 3.0, delta, inner);
  State middle = delta;
  a.multiply_add(dt_s / 2.0, inner, middle);
  a.multiply_add(dt_s, middle, delta);
}

}  // namespace usv::est
