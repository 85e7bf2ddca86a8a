#pragma once
/// The state of the onboard estimator: the 8 MPC states, the two gyro biases, and two "consider"
/// states for the error of the disturbance observer's estimate d_hat.
#include <Eigen/Core>

#include "model/vessel_types.hpp"

namespace usv::est {

inline constexpr int kEstimatedDim = kStateDim + 2;  ///< [x, y, phi, psi, u, v, p, r, b_p, b_r], 10
inline constexpr int kConsiderDim = 2;               ///< [e_u, e_v], the surge and sway force error of d_hat
inline constexpr int kEkfStateDim = kEstimatedDim + kConsiderDim;  ///< 12

/// s = [chi; b_p; b_r; e_u; e_v]: chi as usv::State (x, y in m, phi, psi in rad, u, v in m/s,
/// p, r in rad/s), b_p and b_r the roll- and yaw-rate gyro biases (rad/s), e_u and e_v (N) the
/// error d - d_hat of the disturbance observer's surge and sway estimate. e_u and e_v are
/// *consider* states (Schmidt): their uncertainty is propagated and taken into account in every
/// update, but they are never estimated (their gain is zero, their mean stays 0), so the filter
/// does not estimate the current or any force (docs/estimation.md).
using EkfVector = Eigen::Matrix<double, kEkfStateDim, 1>;
/// Covariance of s and Jacobians df/ds, 12 x 12.
using EkfMatrix = Eigen::Matrix<double, kEkfStateDim, kEkfStateDim>;
/// A scalar measurement's Jacobian dh/ds, 1 x 12.
using EkfRow = Eigen::Matrix<double, 1, kEkfStateDim>;

/// Indices of the states after the first eight (usv::StateIndex).
enum ExtraStateIndex : int {
  kBiasP = kStateDim,
  kBiasR = kStateDim + 1,
  kForceErrorU = kEstimatedDim,
  kForceErrorV = kEstimatedDim + 1,
};

}  // namespace usv::est
