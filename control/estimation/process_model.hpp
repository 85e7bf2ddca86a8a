#pragma once
/// The estimator's process model: the 4-DOF vessel model driven by the applied input tau and the
/// disturbance observer's d_hat (a known input), and constant gyro biases; its Jacobian and the
/// propagation of the mean and covariance over one substep.
#include "estimation/ekf_settings.hpp"
#include "estimation/ekf_state.hpp"
#include "model/vessel_params.hpp"

namespace usv::est {

/// s' = f(s, tau, d_hat) = [vessel_dynamics(chi, tau, d_hat); 0; 0].
EkfVector ekf_dynamics(const VesselParams& q, const EkfVector& s, const Input& tau, const Disturbance& d_hat);

/// df/ds: vessel_state_jacobian in the top-left 8 x 8, zero bias rows and columns.
EkfMatrix ekf_jacobian(const VesselParams& q, const EkfVector& s);

/// Diagonal of the continuous process noise intensity Qc = G W G' (10): force PSDs divided by
/// m_ii^2 on u, v, p, r ((m/s^2)^2 s, (rad/s^2)^2 s), bias PSDs on b_p, b_r, position PSD on x, y.
EkfVector process_noise_intensity(const VesselParams& q, const ProcessNoise& noise);

/// One substep of length dt_s (> 0, <= 0.01 s intended) with tau and d_hat held:
///   mean:        RK4 of the vessel model (usv::rk4_step), biases held;
///   covariance:  P <- Phi P Phi' + Qd,  Phi = I + A dt + (A dt)^2 / 2 + (A dt)^3 / 6
///                (A = df/ds at the start of the substep),
///                Qd = Qc dt + (A Qc + Qc A') dt^2 / 2 + (A^2 Qc + 2 A Qc A' + Qc A'^2) dt^3 / 6
///                (the integral of e^{A t} Qc e^{A' t} over the substep, to third order in dt).
/// qc is process_noise_intensity(). P stays symmetric (symmetrized).
void propagate(const VesselParams& q, const EkfVector& qc, const Input& tau, const Disturbance& d_hat, double dt_s,
               EkfVector& s, EkfMatrix& p);

/// The mean part of propagate() alone, on the 8 vessel states (the output predictor).
State propagate_mean(const VesselParams& q, const State& chi, const Input& tau, const Disturbance& d_hat,
                     double dt_s);

}  // namespace usv::est
