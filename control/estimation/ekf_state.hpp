#pragma once
/// The state of the onboard estimator: the 8 MPC states and the two gyro biases.
#include <Eigen/Core>

#include "model/vessel_types.hpp"

namespace usv::est {

inline constexpr int kEkfStateDim = kStateDim + 2;  ///< [x, y, phi, psi, u, v, p, r, b_p, b_r], 10

/// s = [chi; b_p; b_r]: chi as usv::State (x, y in m, phi, psi in rad, u, v in m/s, p, r in
/// rad/s), b_p and b_r the roll- and yaw-rate gyro biases (rad/s). No current / disturbance
/// state: the force disturbance d_hat of the disturbance observer is an input (docs/estimation.md).
using EkfVector = Eigen::Matrix<double, kEkfStateDim, 1>;
/// Covariance of s and Jacobians df/ds, 10 x 10.
using EkfMatrix = Eigen::Matrix<double, kEkfStateDim, kEkfStateDim>;
/// A scalar measurement's Jacobian dh/ds, 1 x 10.
using EkfRow = Eigen::Matrix<double, 1, kEkfStateDim>;

/// Indices of the biases in EkfVector (the first eight are usv::StateIndex).
enum BiasIndex : int { kBiasP = kStateDim, kBiasR = kStateDim + 1 };

}  // namespace usv::est
