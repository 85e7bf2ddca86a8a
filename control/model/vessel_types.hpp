#pragma once
#include <Eigen/Core>

namespace usv {

inline constexpr int kStateDim = 8;        ///< chi = [x, y, phi, psi, u, v, p, r]
inline constexpr int kInputDim = 3;        ///< tau = [tau_u, tau_p, tau_r]
inline constexpr int kDisturbanceDim = 4;  ///< d = [d_u, d_v, d_p, d_r]

/// Vessel state chi: x, y (m, north/east, local earth frame), phi (roll, rad), psi (yaw, rad),
/// u, v (surge/sway, m/s), p, r (roll/yaw rate, rad/s).
using State = Eigen::Matrix<double, kStateDim, 1>;
/// Generalized forces tau: surge force (N), roll moment (N m), yaw moment (N m).
using Input = Eigen::Matrix<double, kInputDim, 1>;
/// Disturbance d on surge (N), sway (N), roll (N m), yaw (N m).
using Disturbance = Eigen::Matrix<double, kDisturbanceDim, 1>;
/// df/dchi, 8 x 8.
using StateJacobian = Eigen::Matrix<double, kStateDim, kStateDim>;
/// df/dtau, 8 x 3.
using InputJacobian = Eigen::Matrix<double, kStateDim, kInputDim>;

/// Indices into State, so code reads chi[kPsi] instead of chi[3].
enum StateIndex : int { kX = 0, kY = 1, kPhi = 2, kPsi = 3, kU = 4, kV = 5, kP = 6, kR = 7 };
/// Indices into Input.
enum InputIndex : int { kTauU = 0, kTauP = 1, kTauR = 2 };
/// Indices into Disturbance.
enum DisturbanceIndex : int { kDu = 0, kDv = 1, kDp = 2, kDr = 3 };

/// A vessel at rest at (x_m, y_m) with heading psi_rad, level.
inline State state_at_rest(double x_m, double y_m, double psi_rad = 0.0) {
  State chi = State::Zero();
  chi[kX] = x_m;
  chi[kY] = y_m;
  chi[kPsi] = psi_rad;
  return chi;
}

}  // namespace usv
