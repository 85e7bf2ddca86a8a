#pragma once
/// The terminal ingredients of the quasi-infinite-horizon MPC (paper.md section 4, item 4) at one
/// linearization point: the incremental model (Phi_t, M_t), the LQR gain K from the DARE, the
/// Lyapunov weight P of Eq. 14 and the spreads that give the terminal level for any reference
/// input. They do not depend on the horizon, so they are compiled once, here, not per QihMpc size.
#include <Eigen/Core>

#include "model/vessel_params.hpp"
#include "model/vessel_types.hpp"
#include "mpc/condensing.hpp"
#include "mpc/mpc_settings.hpp"
#include "mpc/riccati.hpp"

namespace usv::mpc {

struct TerminalIngredients {
  using XiMatrix = Eigen::Matrix<double, kXiDim, kXiDim>;
  XiMatrix phi = XiMatrix::Identity();                                                  ///< Phi_t, 11 x 11
  Eigen::Matrix<double, kXiDim, kInputDim> m = Eigen::Matrix<double, kXiDim, kInputDim>::Zero();     ///< M_t, 11 x 3
  Eigen::Matrix<double, kInputDim, kXiDim> gain = Eigen::Matrix<double, kInputDim, kXiDim>::Zero();  ///< K, 3 x 11
  XiMatrix weight = XiMatrix::Identity();                                               ///< P, 11 x 11
  bool weight_positive = false;  ///< P is positive definite (else the level is 0)
  /// c_i' P^-1 c_i for the rows K (increments) and K + [0 I] (absolute inputs) of the level.
  Eigen::Matrix<double, 2 * kInputDim, 1> spreads = Eigen::Matrix<double, 2 * kInputDim, 1>::Zero();
  MatrixEquationStatus dare_status = MatrixEquationStatus::kNotConverged;
  MatrixEquationStatus lyapunov_status = MatrixEquationStatus::kNotConverged;
};

/// The ingredients with the model linearized at `lin` (Euler step of settings.period_s). P is mu
/// times the DARE solution when that solves Eq. 14 to 1e-9 relative (it does, exactly, when the
/// DARE converged), else Smith's doubling; when that does not converge, the DARE solution.
TerminalIngredients compute_terminal_ingredients(const VesselParams& params, const MpcSettings& settings,
                                                 const State& lin);

}  // namespace usv::mpc
