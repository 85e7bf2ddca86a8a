#pragma once
/// The quasi-infinite-horizon MPC of paper.md section 4 for one vessel: linearized prediction,
/// incremental inputs, LQR terminal controller with Lyapunov terminal weight and terminal level,
/// condensed QP solved by our active-set solver, warm start, fallback. Fixed-size, no heap.
#include <Eigen/Core>
#include <array>
#include <cmath>

#include "common/angles.hpp"
#include "formation/input_limits.hpp"
#include "model/vessel_model.hpp"
#include "mpc/condensing.hpp"
#include "mpc/heading_rotation.hpp"
#include "mpc/mpc_settings.hpp"
#include "mpc/terminal_ingredients.hpp"
#include "qp/qp_solver.hpp"

namespace usv::mpc {

/// Desired states and inputs over the horizon, s = k .. k+Np.
template <int Np>
struct MpcReference {
  std::array<State, Np + 1> chi;
  std::array<Input, Np + 1> tau;
};

/// What one step did.
struct MpcStepReport {
  Input tau = Input::Zero();               ///< applied input tau(k) = tau(k-1) + dtau(k|k)
  Input dtau = Input::Zero();
  qp::QpStatus qp_status = qp::QpStatus::kInvalid;
  int qp_iterations = 0;
  bool fallback = false;                   ///< the terminal law was applied instead of the QP
  bool terminal_inside = false;            ///< xi(k+Np)' P xi(k+Np) <= a after the solve
  double terminal_value = 0.0;             ///< xi(k+Np)' P xi(k+Np)
  double terminal_level = 0.0;             ///< a
  MatrixEquationStatus dare_status = MatrixEquationStatus::kNotConverged;
  MatrixEquationStatus lyapunov_status = MatrixEquationStatus::kNotConverged;
  bool terminal_recomputed = false;        ///< DARE and Lyapunov were solved at this step (not reused)
};

/// Benchmarks only (tests/bench/bench_mpc.cpp): calls the private stages of QihMpc::step() one
/// at a time to time them. Declared here, defined by the benchmark; nothing in control/ uses it.
template <class Mpc>
struct QihMpcStageAccess;

template <int Np, int Nc>
class QihMpc {
  friend struct QihMpcStageAccess<QihMpc>;
  static_assert(Nc >= 1 && Nc <= Np, "control horizon must be within the prediction horizon");

 public:
  static constexpr int kDecision = kInputDim * Nc;  ///< U = [dtau(k); ...; dtau(k+Nc-1)]
  using Solver = qp::QpSolver<kDecision, kDecision>;
  using Problem = qp::QpProblem<kDecision, kDecision>;
  using Decision = Eigen::Matrix<double, kDecision, 1>;
  using Reference = MpcReference<Np>;
  using StateMatrix = Eigen::Matrix<double, kStateDim, kStateDim>;
  using XiMatrix = Eigen::Matrix<double, kXiDim, kXiDim>;
  using Sensitivity = Eigen::Matrix<double, kStateDim, kDecision>;  ///< dx(s)/dU, 8 x 3Nc
  using StepResponses = std::array<InputJacobian, Np + 1>;

  QihMpc(const VesselParams& params, const MpcSettings& settings)
      : params_(params), settings_(settings), input_jacobian_(vessel_input_jacobian(params)) {
    working_set_.clear();
    // The rows tau(k-1) + sum dtau: the same at every step (only their bounds move).
    for (int i = 0; i < Nc; ++i) problem_.A.template middleRows<kInputDim>(kInputDim * i) = selector(i);
  }

  /// Forgets the previous solution (no warm start, no reused terminal ingredients at the next step).
  void reset() {
    working_set_.clear();
    terminal_cached_ = false;
  }

  /// One control step from the measured state chi, the input applied until now and the desired
  /// trajectory; d_hat is held constant over the horizon (Eq. 17).
  MpcStepReport step(const State& chi, const Input& tau_prev, const Reference& ref_in, const Disturbance& d_hat);

  /// Predicted states x(s|k), s = k .. k+Np+1 (the last by the terminal law), after step().
  const std::array<State, Np + 2>& predicted_states() const { return predicted_states_; }
  /// Predicted inputs tau(s|k), s = k .. k+Np (the last by the terminal law), after step().
  const std::array<Input, Np + 1>& predicted_inputs() const { return predicted_inputs_; }
  /// The QP of the last step (for --dump-qp and tests).
  const Problem& last_problem() const { return problem_; }
  /// Terminal gain K (3 x 11), weight P (11 x 11) and level a of the last step.
  const Eigen::Matrix<double, kInputDim, kXiDim>& terminal_gain() const { return gain_; }
  const XiMatrix& terminal_weight() const { return terminal_weight_; }
  double terminal_level() const { return terminal_level_; }
  /// Incremental model (Phi_t, M_t) of the last terminal linearization.
  const XiMatrix& augmented_a() const { return phi_t_; }
  const Eigen::Matrix<double, kXiDim, kInputDim>& augmented_b() const { return m_t_; }
  /// Condensed predictions: x(s) = free(s) + sensitivity(s) U, s = 0 .. Np.
  const std::array<State, Np + 1>& free_response() const { return free_; }
  Sensitivity sensitivity(int s) const {
    Sensitivity out = Sensitivity::Zero();
    for (int i = 0; i < Nc && i < s; ++i) out.template middleCols<kInputDim>(kInputDim * i) = step_[at(s - i)];
    return out;
  }
  /// Step responses S_n = sum_{j<n} A^j B, n = 0 .. Np (condensing.hpp).
  const StepResponses& step_responses() const { return step_; }
  /// Prediction model x(s+1) = A x(s) + B tau(s) + c(s).
  const StateMatrix& model_a() const { return a_; }
  const InputJacobian& model_b() const { return b_; }
  const std::array<State, Np + 1>& model_c() const { return c_; }

 private:
  static std::size_t at(int i) { return static_cast<std::size_t>(i); }

  /// Cumulative-sum selector: tau(s) = tau(k-1) + selector(s) U.
  static Eigen::Matrix<double, kInputDim, kDecision> selector(int s) {
    Eigen::Matrix<double, kInputDim, kDecision> t = Eigen::Matrix<double, kInputDim, kDecision>::Zero();
    const int last = s < Nc - 1 ? s : Nc - 1;
    for (int i = 0; i <= last; ++i) {
      t.template block<kInputDim, kInputDim>(0, kInputDim * i).setIdentity();
    }
    return t;
  }

  State linearization_point(State x) const {
    const double limit = settings_.max_linearization_roll_rad;
    x[kPhi] = std::clamp(x[kPhi], -limit, limit);
    return x;
  }

  void terminal_ingredients(const Reference& ref, MpcStepReport& report) {
    State lin = linearization_point(ref.chi[0]);
    lin[kU] = std::max(lin[kU], settings_.min_terminal_speed_mps);
    // Positions enter no Jacobian; the heading only through the rotation when x and y weigh alike.
    const bool rotate = settings_.q_diagonal[kX] == settings_.q_diagonal[kY];
    const HeadingRotation t = rotate ? HeadingRotation::of(lin[kPsi]) : HeadingRotation{};
    State key = lin;
    key[kX] = 0.0;
    key[kY] = 0.0;
    if (rotate) key[kPsi] = 0.0;
    report.terminal_recomputed = !terminal_reusable(key);
    if (report.terminal_recomputed) {
      terminal_ = compute_terminal_ingredients(params_, settings_, key);
      cached_key_ = key;
      terminal_cached_ = true;
    }
    report.dare_status = terminal_.dare_status;
    report.lyapunov_status = terminal_.lyapunov_status;
    phi_t_ = terminal_.phi;
    rotate_rows_xy(phi_t_, t);
    rotate_cols_xy(phi_t_, t);
    m_t_ = terminal_.m;
    rotate_rows_xy(m_t_, t);
    gain_ = terminal_.gain;
    rotate_cols_xy(gain_, t);
    terminal_weight_ = terminal_.weight;
    rotate_rows_xy(terminal_weight_, t);
    rotate_cols_xy(terminal_weight_, t);
    // Level a: the terminal law keeps increments and absolute inputs inside their bounds on Omega.
    Eigen::Matrix<double, 2 * kInputDim, 1> bounds;
    const Input& tau_ref = ref.tau[Np - 1];
    for (int i = 0; i < kInputDim; ++i) {
      bounds[i] = settings_.limits.dtau_max[i];
      bounds[kInputDim + i] =
          std::min(settings_.limits.tau_max[i] - tau_ref[i], tau_ref[i] - settings_.limits.tau_min[i]);
    }
    terminal_level_ =
        terminal_.weight_positive ? ellipsoid_level_from_spreads<2 * kInputDim>(terminal_.spreads, bounds) : 0.0;
  }

  bool terminal_reusable(const State& key) const {
    const TerminalReuse& tol = settings_.terminal_reuse;
    if (!terminal_cached_ || !tol.enabled) return false;
    const State d = (key - cached_key_).cwiseAbs();
    return d[kU] <= tol.speed_mps && d[kV] <= tol.speed_mps && d[kP] <= tol.rate_radps && d[kR] <= tol.rate_radps &&
           d[kPhi] <= tol.roll_rad && d[kPsi] <= tol.heading_rad;
  }

  void prediction_model(const State& chi, const Input& tau_prev, const Reference& ref, const Disturbance& d_hat) {
    const double h = settings_.period_s;
    b_ = h * input_jacobian_;
    if (settings_.linearization == Linearization::kCurrentState) {
      const State lin = linearization_point(chi);
      a_ = StateMatrix::Identity() + h * vessel_state_jacobian(params_, lin);
      const State c = lin + h * vessel_dynamics(params_, lin, tau_prev, d_hat) - a_ * lin - b_ * tau_prev;
      c_.fill(c);
    } else {
      a_ = StateMatrix::Identity() + h * vessel_state_jacobian(params_, linearization_point(ref.chi[0]));
      for (int s = 0; s <= Np; ++s) {
        const State& xd = ref.chi[s];
        c_[s] = xd + h * vessel_dynamics(params_, xd, ref.tau[s], d_hat) - a_ * xd - b_ * ref.tau[s];
      }
    }
  }

  void condense(const State& chi, const Input& tau_prev, const Reference& ref) {
    ::usv::mpc::step_responses<Np>(a_, b_, step_);
    free_[0] = chi;
    for (int s = 0; s < Np; ++s) free_[at(s + 1)] = a_ * free_[at(s)] + b_ * tau_prev + c_[at(s)];
    std::array<State, Np + 1> free_error;
    for (int s = 0; s <= Np; ++s) free_error[at(s)] = free_[at(s)] - ref.chi[at(s)];
    condensed_cost<Np, Nc>(step_, settings_.q_diagonal, settings_.r_diagonal, terminal_weight_, free_error,
                           tau_prev - ref.tau[Np - 1], problem_.H, problem_.g);
    const InputLimits& lim = settings_.limits;
    for (int i = 0; i < Nc; ++i) {
      problem_.lb.template segment<kInputDim>(kInputDim * i) = -lim.dtau_max;
      problem_.ub.template segment<kInputDim>(kInputDim * i) = lim.dtau_max;
      // A previous input outside the box (never produced here) would make the rows infeasible.
      const Input base = tau_prev.cwiseMax(lim.tau_min).cwiseMin(lim.tau_max);
      problem_.lbA.template segment<kInputDim>(kInputDim * i) = lim.tau_min - base;
      problem_.ubA.template segment<kInputDim>(kInputDim * i) = lim.tau_max - base;
    }
  }

  /// The previous working set moved one step earlier (the shift of the warm start).
  typename Solver::WorkingSet shifted_working_set() const {
    typename Solver::WorkingSet shifted;
    shifted.clear();
    for (int part = 0; part < 2; ++part) {  // bounds, then rows
      const int base = part * kDecision;
      for (int i = 0; i + 1 < Nc; ++i) {
        for (int j = 0; j < kInputDim; ++j) {
          const int to = base + kInputDim * i + j;
          const int from = to + kInputDim;
          shifted.side[static_cast<std::size_t>(to)] = working_set_.side[static_cast<std::size_t>(from)];
        }
      }
    }
    return shifted;
  }

  Eigen::Matrix<double, kXiDim, 1> terminal_state(const Reference& ref) const {
    Eigen::Matrix<double, kXiDim, 1> xi;
    xi << predicted_states_[Np] - ref.chi[Np], predicted_inputs_[Np - 1] - ref.tau[Np - 1];
    return xi;
  }

  void predict(const Input& tau_prev, const Decision& u, const Reference& ref) {
    for (int s = 0; s <= Np; ++s) {
      State x = free_[at(s)];
      for (int i = 0; i < Nc && i < s; ++i) x.noalias() += step_[at(s - i)] * u.template segment<kInputDim>(kInputDim * i);
      predicted_states_[at(s)] = x;
    }
    Input tau = tau_prev;
    for (int s = 0; s < Np; ++s) {
      if (s < Nc) tau += u.template segment<kInputDim>(kInputDim * s);
      predicted_inputs_[at(s)] = tau;
    }
    const Eigen::Matrix<double, kXiDim, 1> xi = terminal_state(ref);
    predicted_inputs_[Np] =
        apply_input_limits(settings_.limits, predicted_inputs_[Np - 1] + gain_ * xi, predicted_inputs_[Np - 1]);
    predicted_states_[Np + 1] = a_ * predicted_states_[Np] + b_ * predicted_inputs_[Np] + c_[Np];
  }

  VesselParams params_;
  MpcSettings settings_;
  InputJacobian input_jacobian_;                              ///< df/dtau, 8 x 3 (constant)
  StateMatrix a_ = StateMatrix::Identity();                   ///< prediction A, 8 x 8
  InputJacobian b_ = InputJacobian::Zero();                   ///< prediction B, 8 x 3
  std::array<State, Np + 1> c_{};                             ///< prediction affine terms, 8 each
  std::array<State, Np + 1> free_{};                          ///< free response, 8 each
  StepResponses step_{};                                      ///< S_n, 8 x 3 each
  XiMatrix phi_t_ = XiMatrix::Identity();                     ///< Phi_t, 11 x 11
  Eigen::Matrix<double, kXiDim, kInputDim> m_t_ = Eigen::Matrix<double, kXiDim, kInputDim>::Zero();  ///< M_t, 11 x 3
  Eigen::Matrix<double, kInputDim, kXiDim> gain_ = Eigen::Matrix<double, kInputDim, kXiDim>::Zero();  ///< K, 3 x 11
  XiMatrix terminal_weight_ = XiMatrix::Identity();           ///< P, 11 x 11
  double terminal_level_ = 0.0;                               ///< a
  // Terminal ingredients at psi = 0 (or at the heading, when not rotation-invariant), for reuse.
  bool terminal_cached_ = false;
  State cached_key_ = State::Zero();
  TerminalIngredients terminal_;
  Problem problem_;
  Solver solver_;
  typename Solver::WorkingSet working_set_;
  std::array<State, Np + 2> predicted_states_{};
  std::array<Input, Np + 1> predicted_inputs_{};
};

// Out of the class body, so that a translation unit that sees an `extern template` below does not
// compile the controller again.
template <int Np, int Nc>
MpcStepReport QihMpc<Np, Nc>::step(const State& chi, const Input& tau_prev, const Reference& ref_in,
                                   const Disturbance& d_hat) {
  MpcStepReport report;
  // The desired heading on the branch nearest the vessel's, so errors are wrapped.
  Reference ref = ref_in;
  const double turns = std::round((chi[kPsi] - ref.chi[0][kPsi]) / (2.0 * kPi));
  for (State& x : ref.chi) x[kPsi] += 2.0 * kPi * turns;

  terminal_ingredients(ref, report);
  prediction_model(chi, tau_prev, ref, d_hat);
  condense(chi, tau_prev, ref);

  const bool solved = solver_.solve(problem_, shifted_working_set(), settings_.qp) == qp::QpStatus::kOptimal;
  report.qp_status = solver_.status();
  report.qp_iterations = solver_.iterations();
  Decision u = Decision::Zero();
  if (solved) {
    u = solver_.x();
    working_set_ = solver_.working_set();
    report.dtau = u.template head<kInputDim>();
    report.tau = tau_prev + report.dtau;
  } else {
    // Terminal law dtau = K xi at the current point, within the limits.
    working_set_.clear();
    Eigen::Matrix<double, kXiDim, 1> xi0;
    xi0 << chi - ref.chi[0], tau_prev - ref.tau[0];
    xi0[kPsi] = wrap_angle_rad(xi0[kPsi]);
    report.tau = apply_input_limits(settings_.limits, tau_prev + gain_ * xi0, tau_prev);
    report.dtau = report.tau - tau_prev;
    report.fallback = true;
    u.template head<kInputDim>() = report.dtau;
  }
  predict(tau_prev, u, ref);
  const Eigen::Matrix<double, kXiDim, 1> xi_n = terminal_state(ref);
  report.terminal_value = xi_n.dot(terminal_weight_ * xi_n);
  report.terminal_level = terminal_level_;
  report.terminal_inside = report.terminal_value <= terminal_level_;
  return report;
}

// The horizons the product runs (control/controller/controller_settings.hpp: kArticleHorizon,
// kOursHorizon, kFineHorizon / kFineControlHorizon), compiled once in control/instances/.
extern template class QihMpc<7, 7>;
extern template class QihMpc<20, 20>;
extern template class QihMpc<40, 20>;

}  // namespace usv::mpc
