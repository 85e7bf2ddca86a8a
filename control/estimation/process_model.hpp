#pragma once
/// The estimator's process model: the 4-DOF vessel model driven by the applied input tau and the
/// disturbance observer's d_hat (a known input), constant gyro biases, and the consider states
/// e = [e_u, e_v] of d_hat's error; its Jacobian and the propagation of the mean and covariance
/// over one substep.
///
///   chi' = vessel_dynamics(chi, tau, d_hat + [e_u, e_v, 0, 0]) + white force noise / m_ii
///   b'   = white (random walk)
///   e'   = -e / T + white    while the observer runs: Gauss-Markov, stationary sigma_e
///   e'   = white             while it holds (dead reckoning): a random walk of drift PSD q_h
///   w'   = -w / T_w + white  the GNSS wander: Gauss-Markov, stationary sigma_w, always
/// The means of e and w are 0 and stay 0 (they are never estimated), so the mean is the vessel
/// model under d_hat; e and w shape the covariance only.
#include "estimation/ekf_settings.hpp"
#include "estimation/ekf_state.hpp"
#include "estimation/sparse_entries.hpp"
#include "model/vessel_params.hpp"

namespace usv::est {

/// The constants of the process model, derived once from the parameters and the settings.
struct ProcessModel {
  VesselParams params;
  EkfVector qc_running = EkfVector::Zero();  ///< diagonal of Qc while the observer runs (14)
  EkfVector qc_held = EkfVector::Zero();     ///< diagonal of Qc while it holds (14)
  double force_error_decay_ps = 0.0;         ///< 1 / T of e while the observer runs (1/s)
  double gnss_wander_decay_ps = 0.0;         ///< 1 / T_w of w (1/s)
};

/// Qc = G W G': white force PSDs divided by m_ii^2 on u, v, p, r ((m/s^2)^2 s, (rad/s^2)^2 s),
/// bias PSDs on b_p, b_r, position PSD on x, y, on e_u, e_v 2 sigma_e^2 / T (running) or the
/// held drift PSD (N^2 / s), and on w_x, w_y 2 sigma_w^2 / T_w (m^2 / s).
ProcessModel make_process_model(const VesselParams& params, const ProcessNoise& noise);

/// s' = f(s, tau, d_hat):
///   [vessel_dynamics(chi, tau, d_hat + [e_u, e_v, 0, 0]); 0; 0; -e / T or 0; -w / T_w].
EkfVector ekf_dynamics(const ProcessModel& model, const EkfVector& s, const Input& tau, const Disturbance& d_hat,
                       bool held);

/// df/ds (14 x 14): vessel_state_jacobian in the top-left 8 x 8, du'/de_u = 1 / m11,
/// dv'/de_v = 1 / m22, de'/de = -1 / T (running) or 0 (held), dw'/dw = -1 / T_w, zero elsewhere.
EkfMatrix ekf_jacobian(const ProcessModel& model, const EkfVector& s, bool held);

/// One substep of length dt_s (> 0, <= 0.01 s intended) with tau and d_hat held:
///   mean:        RK4 of the vessel model (usv::rk4_step) under d_hat, the other states held;
///   covariance:  P <- Phi (P + Qc dt / 2) Phi' + Qc dt / 2,
///                Phi = I + A dt + (A dt)^2 / 2 + (A dt)^3 / 6 (A = df/ds at the start of the
///                substep): Phi P Phi' to third order in dt, and the trapezoidal rule for
///                Qd = integral of e^{A t} Qc e^{A' t} over the substep, whose error is
///                (A^2 Qc + 2 A Qc A' + Qc A'^2) dt^3 / 12, about (omega dt)^2 / 12 of Qd for the
///                fastest mode (roll, omega = 5.8 rad/s): 3e-4 at 10 ms, 2e-5 at 2.5 ms.
/// Phi M Phi' is applied by Horner's scheme with A's nonzeros (SparseEntries, 30 of 196): six
/// sparse products of about 420 multiply-adds instead of dense 14 x 14 x 14 ones. P stays
/// symmetric (symmetrized).
void propagate(const ProcessModel& model, bool held, const Input& tau, const Disturbance& d_hat, double dt_s,
               EkfVector& s, EkfMatrix& p);

/// The mean part of propagate() alone, on the 8 vessel states (the output predictor).
State propagate_mean(const VesselParams& q, const State& chi, const Input& tau, const Disturbance& d_hat,
                     double dt_s);

/// delta <- Phi delta for the 8 vessel states, Phi = exp(A dt) to third order, with A's nonzeros:
/// how a correction delta of the state at the start of the substep moves its end (the output
/// predictor's correction).
void propagate_correction(const SparseEntries<kStateDim>& a, double dt_s, State& delta);

}  // namespace usv::est
