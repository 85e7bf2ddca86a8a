#include "mpc/terminal_ingredients.hpp"

#include <Eigen/Cholesky>

#include "model/vessel_model.hpp"

namespace usv::mpc {

// The extern templates of riccati.hpp.
static_assert(kXiDim == 11 && kInputDim == 3, "update the extern templates of riccati.hpp");
template MatrixEquationStatus solve_dare<11, 3>(const Eigen::Matrix<double, 11, 11>&, const Eigen::Matrix<double, 11, 3>&,
                                                const Eigen::Matrix<double, 11, 11>&, const Eigen::Matrix<double, 3, 3>&,
                                                Eigen::Matrix<double, 11, 11>&, Eigen::Matrix<double, 3, 11>&, int,
                                                double);
template MatrixEquationStatus solve_discrete_lyapunov<11>(const Eigen::Matrix<double, 11, 11>&,
                                                          const Eigen::Matrix<double, 11, 11>&,
                                                          Eigen::Matrix<double, 11, 11>&, int, double);

namespace {
/// Relative residual below which mu X is taken as Eq. 14's solution (the DARE stops at 1e-13).
constexpr double kLyapunovResidualTolerance = 1e-9;
}  // namespace

TerminalIngredients compute_terminal_ingredients(const VesselParams& params, const MpcSettings& settings,
                                                 const State& lin) {
  using XiMatrix = TerminalIngredients::XiMatrix;
  TerminalIngredients out;
  const double h = settings.period_s;
  const StateJacobian ad = StateJacobian::Identity() + h * vessel_state_jacobian(params, lin);
  const InputJacobian bd = h * vessel_input_jacobian(params);
  out.phi.setZero();
  out.phi.topLeftCorner<kStateDim, kStateDim>() = ad;
  out.phi.topRightCorner<kStateDim, kInputDim>() = bd;
  out.phi.bottomRightCorner<kInputDim, kInputDim>().setIdentity();
  out.m.topRows<kStateDim>() = bd;
  out.m.bottomRows<kInputDim>().setIdentity();
  XiMatrix q_bar = XiMatrix::Zero();
  q_bar.diagonal().head<kStateDim>() = settings.q_diagonal;
  q_bar.diagonal().tail<kInputDim>().setOnes();
  const Eigen::Matrix<double, kInputDim, kInputDim> r = settings.r_diagonal.asDiagonal();
  XiMatrix riccati;
  out.dare_status = solve_dare<kXiDim, kInputDim>(out.phi, out.m, q_bar, r, riccati, out.gain);
  const XiMatrix closed = out.phi + out.m * out.gain;
  const XiMatrix q_mu = settings.mu * (q_bar + out.gain.transpose() * r * out.gain);
  // With K from X, the Riccati equation rearranged is Phi_K' X Phi_K - X + Q_bar + K'RK = 0, so
  // Eq. 14's P is mu X. Its residual is checked; the doubling runs only when the check fails.
  out.weight = settings.mu * riccati;
  const XiMatrix residual = closed.transpose().lazyProduct(out.weight).lazyProduct(closed) - out.weight + q_mu;
  const bool identity_holds = out.dare_status == MatrixEquationStatus::kConverged && residual.allFinite() &&
                              residual.norm() <= kLyapunovResidualTolerance * out.weight.norm();
  if (identity_holds) {
    out.lyapunov_status = MatrixEquationStatus::kConverged;
  } else {
    out.lyapunov_status = solve_discrete_lyapunov<kXiDim>(closed, q_mu, out.weight);
    if (out.lyapunov_status != MatrixEquationStatus::kConverged) out.weight = riccati;
  }
  const Eigen::LLT<XiMatrix> llt(out.weight);
  out.weight_positive = llt.info() == Eigen::Success;
  const XiMatrix p_inv = llt.solve(XiMatrix::Identity());
  Eigen::Matrix<double, 2 * kInputDim, kXiDim> rows;
  for (int i = 0; i < kInputDim; ++i) {
    rows.row(i) = out.gain.row(i);
    rows.row(kInputDim + i) = out.gain.row(i);
    rows(kInputDim + i, kStateDim + i) += 1.0;
  }
  out.spreads = ellipsoid_spreads<kXiDim, 2 * kInputDim>(p_inv, rows);
  return out;
}

}  // namespace usv::mpc
