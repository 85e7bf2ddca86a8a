#pragma once
/// Settings of the quasi-infinite-horizon MPC (qih_mpc.hpp), Table 2 and our choices.
#include <Eigen/Core>

#include "formation/input_limits.hpp"
#include "model/vessel_types.hpp"
#include "mpc/separation.hpp"
#include "qp/qp_types.hpp"

namespace usv::mpc {

/// Where the prediction model is linearized.
enum class Linearization {
  kCurrentState,  ///< ours: at the measured state and previous input (absolute-state LTV prediction)
  kDesired,       ///< the article's: at the desired point chi_d(k), tau_d(k)
};

/// When the terminal ingredients (DARE, Lyapunov, level spreads) of an earlier step are reused:
/// when the terminal linearization point has moved less than these since they were computed.
/// Its heading never counts when Q weighs x and y alike (heading_rotation.hpp). docs/mpc.md.
struct TerminalReuse {
  bool enabled = false;      ///< false: recomputed at every step, as in the article
  double speed_mps = 0.0;    ///< largest change of u and of v
  double rate_radps = 0.0;   ///< largest change of p and of r
  double roll_rad = 0.0;     ///< largest change of the (clamped) roll
  double heading_rad = 0.0;  ///< largest change of psi, only when x and y are weighed differently
};

/// When the prediction model's state Jacobian of an earlier step is held (docs/mpc.md, prediction
/// reuse): while the current-state linearization point has moved less than these since the
/// Jacobian was formed, and the terminal ingredients were not recomputed, A is the held one turned
/// to the current heading and the affine term c stays exact at the current state (so x(k+1|k) is
/// exact for tau(k-1)). The condensed Hessian is then bitwise the held step's, and the QP reuses its
/// factor (qp_solver.hpp). Only when x and y weigh alike (the Hessian is then heading-invariant)
/// and with Linearization::kCurrentState.
struct PredictionReuse {
  bool enabled = false;      ///< false: the Jacobian at the current state at every step
  double speed_mps = 0.0;    ///< largest change of u and of v
  double rate_radps = 0.0;   ///< largest change of p and of r
  double roll_rad = 0.0;     ///< largest change of the (clamped) roll
  /// Largest change of the heading of the terminal point relative to the vessel's: the terminal
  /// weight is turned by the first, the prediction by the second, so the Hessian depends on it.
  double heading_rad = 0.0;
};

/// Settings of the controller (Table 2 and our choices; docs/mpc.md).
struct MpcSettings {
  Eigen::Matrix<double, kStateDim, 1> q_diagonal = Eigen::Matrix<double, kStateDim, 1>::Ones();  ///< Q
  Input r_diagonal = Input::Ones();           ///< R
  double mu = 1.0;                            ///< Lyapunov weight factor of Eq. 14
  double period_s = 0.1;                      ///< h
  InputLimits limits;                         ///< Table 2 bounds
  Linearization linearization = Linearization::kCurrentState;
  double min_terminal_speed_mps = 0.2;        ///< surge floor of the terminal linearization point
  double max_linearization_roll_rad = 0.0;    ///< roll used in Jacobians is clamped to this
  TerminalReuse terminal_reuse;
  PredictionReuse prediction_reuse;
  qp::QpSettings qp;
  SeparationSettings separation;              ///< rows against neighbours (step() with a NeighbourSet)
};

}  // namespace usv::mpc
