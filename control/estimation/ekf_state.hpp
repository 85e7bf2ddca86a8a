#pragma once
/// The state of the onboard estimator: the 8 MPC states, the two gyro biases, and four "consider"
/// states: the error of the disturbance observer's estimate d_hat, and the GNSS receiver's
/// slowly wandering position error.
#include <Eigen/Core>

#include "model/vessel_types.hpp"

namespace usv::est {

inline constexpr int kEstimatedDim = kStateDim + 2;  ///< [x, y, phi, psi, u, v, p, r, b_p, b_r], 10
inline constexpr int kConsiderDim = 4;               ///< [e_u, e_v, w_x, w_y]
inline constexpr int kEkfStateDim = kEstimatedDim + kConsiderDim;  ///< 14

/// s = [chi; b_p; b_r; e_u; e_v; w_x; w_y]: chi as usv::State (x, y in m, phi, psi in rad, u, v
/// in m/s, p, r in rad/s), b_p and b_r the roll- and yaw-rate gyro biases (rad/s), e_u and e_v
/// (N) the error d - d_hat of the disturbance observer's surge and sway estimate, w_x and w_y
/// (m) the GNSS position error that wanders over tens of seconds (multipath, atmosphere, the
/// RTK solution), which the receiver's white noise leaves out. The last four are *consider*
/// states (Schmidt): their uncertainty is propagated and taken into account in every update,
/// but they are never estimated (their gain is zero, their mean stays 0). So the filter does not
/// estimate the current or any force (docs/estimation.md), and does not average the wander away
/// as if it were white; it could not tell it from the position anyway.
using EkfVector = Eigen::Matrix<double, kEkfStateDim, 1>;
/// Covariance of s and Jacobians df/ds, 14 x 14.
using EkfMatrix = Eigen::Matrix<double, kEkfStateDim, kEkfStateDim>;
/// A scalar measurement's Jacobian dh/ds, 1 x 14.
using EkfRow = Eigen::Matrix<double, 1, kEkfStateDim>;

/// Indices of the states after the first eight (usv::StateIndex).
enum ExtraStateIndex : int {
  kBiasP = kStateDim,
  kBiasR = kStateDim + 1,
  kForceErrorU = kEstimatedDim,
  kForceErrorV = kEstimatedDim + 1,
  kGnssWanderX = kEstimatedDim + 2,
  kGnssWanderY = kEstimatedDim + 3,
};

}  // namespace usv::est
