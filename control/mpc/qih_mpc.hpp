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
#include "mpc/separation.hpp"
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
  bool model_held = false;                 ///< the prediction model and Hessian of an earlier step were held
  // Separation (docs/separation.md): only steps given neighbours with rows in range solve the QP
  // with the rows; every other step solves today's QP.
  int separation_rows = 0;                 ///< separation rows of this step's QP (0: today's QP)
  int separation_active = 0;               ///< of them, active at the solution
  double separation_slack = 0.0;           ///< the slack sigma at the solution (0: every row holds)
  /// Neighbours whose rows were held at their least violation before the others' were solved
  /// again (docs/separation.md: one neighbour's rows that cannot hold do not loosen the others').
  int separation_relaxed_neighbours = 0;
  /// The QP with rows was solved (false with rows: today's QP's solution already kept every row,
  /// so it is the solution of the QP with rows too, with sigma = 0).
  bool separation_qp_solved = false;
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
  // The QP with separation rows (docs/separation.md): U and one slack sigma >= 0 (index kSlack);
  // today's 3 Nc input rows first, then kSeparationRows rows, row (j, t) = neighbour slot j at
  // row step t (SeparationSteps<Np>); an unused row is the unit row of sigma with infinite bounds.
  using SeparationStepsOf = SeparationSteps<Np>;
  static constexpr int kSeparationRows = kMaxNeighbours * SeparationStepsOf::kCount;
  static constexpr int kSlack = kDecision;
  static constexpr int kSeparationDecision = kDecision + 1;
  static constexpr int kSeparationQpRows = kDecision + kSeparationRows;
  /// A row held at its least violation gets this much more (1 mm): the first solution then lies
  /// inside it, not on a boundary the next solve could find degenerate.
  static constexpr double kRelaxationMarginM = 1e-3;
  using SeparationSolver = qp::QpSolver<kSeparationDecision, kSeparationQpRows>;
  using SeparationProblem = qp::QpProblem<kSeparationDecision, kSeparationQpRows>;
  using SeparationRows = std::array<SeparationRow, static_cast<std::size_t>(kSeparationRows)>;

  QihMpc(const VesselParams& params, const MpcSettings& settings)
      : params_(params), settings_(settings), input_jacobian_(vessel_input_jacobian(params)) {
    working_set_.clear();
    // The rows tau(k-1) + sum dtau: the same at every step (only their bounds move).
    for (int i = 0; i < Nc; ++i) problem_.A.template middleRows<kInputDim>(kInputDim * i) = selector(i);
    separation_working_set_.clear();
    separation_problem_.A.setZero();
    separation_problem_.A.template topLeftCorner<kDecision, kDecision>() = problem_.A;
    for (int r = 0; r < kSeparationRows; ++r) separation_problem_.A(kDecision + r, kSlack) = 1.0;
    separation_problem_.H.setZero();
  }

  /// Forgets the previous solution (no warm start, no reused terminal ingredients at the next step).
  void reset() {
    working_set_.clear();
    separation_working_set_.clear();
    previous_ids_valid_ = false;
    has_plan_ = false;
    yielding_ = 0;
    terminal_cached_ = false;
    held_valid_ = false;
  }

  /// One control step from the measured state chi, the input applied until now and the desired
  /// trajectory; d_hat is held constant over the horizon (Eq. 17).
  MpcStepReport step(const State& chi, const Input& tau_prev, const Reference& ref_in, const Disturbance& d_hat) {
    return step_impl(chi, tau_prev, ref_in, d_hat, nullptr);
  }

  /// The same step, kept apart from the neighbours by the separation rows (docs/separation.md):
  /// neighbours with rows in range make the QP the one with rows and a slack; with none (an
  /// empty set, or every neighbour out of range) the step is exactly step() above.
  MpcStepReport step(const State& chi, const Input& tau_prev, const Reference& ref_in, const Disturbance& d_hat,
                     const NeighbourSet& neighbours) {
    return step_impl(chi, tau_prev, ref_in, d_hat, &neighbours);
  }

  /// Positions of the last step's plan (its inputs, the terminal law's last) rolled out through the
  /// vessel model, s = 0 .. Np + 1: what this vessel's beacon sends its neighbours (the LTV
  /// prediction below misplaces a turning vessel by metres).
  const std::array<Eigen::Vector2d, Np + 2>& predicted_positions_m() const { return predicted_positions_m_; }
  /// Predicted states x(s|k), s = k .. k+Np+1 (the last by the terminal law), after step().
  const std::array<State, Np + 2>& predicted_states() const { return predicted_states_; }
  /// Predicted inputs tau(s|k), s = k .. k+Np (the last by the terminal law), after step().
  const std::array<Input, Np + 1>& predicted_inputs() const { return predicted_inputs_; }
  /// The QP of the last step (for --dump-qp and tests).
  const Problem& last_problem() const { return problem_; }
  /// Today's QP solver (its multipliers), and the U applied at the last step.
  const Solver& solver() const { return solver_; }
  const Decision& last_decision() const { return last_decision_; }
  /// The separation rows of the last step with neighbours (position space) and its QP with rows
  /// (meaningful when its report's separation_rows > 0).
  const SeparationRows& separation_rows() const { return separation_rows_; }
  /// (Built on demand: a step whose rows all held at today's solution did not need it.)
  const SeparationProblem& last_separation_problem() {
    if (!separation_built_) separation_qp();
    return separation_problem_;
  }
  const SeparationSolver& separation_solver() const { return separation_solver_; }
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

  MpcStepReport step_impl(const State& chi, const Input& tau_prev, const Reference& ref_in, const Disturbance& d_hat,
                          const NeighbourSet* neighbours);

  /// Positions of a rollout of the vessel model (RK2 at h, d_hat held) from chi under the inputs
  /// tau(s) = tau_prev + (dtau_0 + ... + dtau_min(s, Nc-1)): the plant the LTV prediction
  /// approximates. The LTV model is linearized once, at the current state, and predicts a turning
  /// vessel sliding along its initial heading: metres off over a 2 s horizon under full rudder.
  void rollout_positions(const State& chi, const Input& tau_prev, const Decision& u, const Disturbance& d_hat,
                         std::array<Eigen::Vector2d, Np + 2>& positions) const {
    const double h = settings_.period_s;
    State x = chi;
    Input tau = tau_prev;
    positions[0] = x.template head<2>();
    for (int s = 0; s <= Np; ++s) {
      if (s < Nc) tau += u.template segment<kInputDim>(kInputDim * s);
      const State k1 = vessel_dynamics(params_, x, tau, d_hat);
      const State mid = x + 0.5 * h * k1;
      x += h * vessel_dynamics(params_, mid, tau, d_hat);
      positions[at(s + 1)] = x.template head<2>();
    }
  }

  /// This vessel's predicted positions at s = 0 .. Np for the planes (the previous plan's inputs
  /// shifted by one step, rolled out through the vessel model from chi; inputs held after reset()),
  /// and the correction model - LTV of the rows at that plan, so that a row constrains the model's
  /// positions to first order around it: p(s) ~ free(s) + S U + correction(s).
  void own_plan(const State& chi, const Input& tau_prev, const Disturbance& d_hat,
                std::array<Eigen::Vector2d, Np + 1>& plan) {
    Decision u = Decision::Zero();
    if (has_plan_) {
      // tau(s) of the shifted plan: the previous predicted_inputs_[s + 1]; increments from tau_prev.
      Input before = tau_prev;
      for (int i = 0; i < Nc; ++i) {
        const Input& next = predicted_inputs_[at(i + 1 <= Np ? i + 1 : Np)];
        u.template segment<kInputDim>(kInputDim * i) = next - before;
        before = next;
      }
    }
    std::array<Eigen::Vector2d, Np + 2> model;
    rollout_positions(chi, tau_prev, u, d_hat, model);
    const std::array<Eigen::Vector2d, Np + 1> ltv = ltv_positions(u);
    for (int s = 0; s <= Np; ++s) {
      plan[at(s)] = model[at(s)];
      correction_m_[at(s)] = model[at(s)] - ltv[at(s)];
    }
  }

  /// The LTV prediction's positions p(s) = free(s) + sum_i S_{s-i}[x, y] dtau_i, s = 0 .. Np.
  std::array<Eigen::Vector2d, Np + 1> ltv_positions(const Decision& u) const {
    std::array<Eigen::Vector2d, Np + 1> p;
    for (int s = 0; s <= Np; ++s) {
      Eigen::Vector2d x = free_[at(s)].template head<2>();
      for (int i = 0; i < Nc && i < s; ++i) {
        x.noalias() += step_[at(s - i)].template topRows<2>() * u.template segment<kInputDim>(kInputDim * i);
      }
      p[at(s)] = x;
    }
    return p;
  }

  /// separation_problem_ from today's QP (problem_) and separation_rows_: the position of step s
  /// is free(s) + sum_i S_{s-i}[x, y] dtau_i (the condensed prediction), so the row
  /// n' p_s - w sigma <= offset is sum_i n' S_{s-i}[x, y] dtau_i - w sigma <= offset - n' free(s).
  void separation_qp() {
    separation_built_ = true;
    SeparationProblem& qp = separation_problem_;
    const SeparationSettings& sep = settings_.separation;
    qp.H.template topLeftCorner<kDecision, kDecision>() = problem_.H;
    qp.H(kSlack, kSlack) = sep.slack_weight;
    qp.g.template head<kDecision>() = problem_.g;
    qp.g[kSlack] = sep.slack_penalty;
    qp.lb.template head<kDecision>() = problem_.lb;
    qp.ub.template head<kDecision>() = problem_.ub;
    qp.lb[kSlack] = 0.0;
    qp.ub[kSlack] = SeparationProblem::kInf();
    qp.lbA.template head<kDecision>() = problem_.lbA;
    qp.ubA.template head<kDecision>() = problem_.ubA;
    for (int r = 0; r < kSeparationRows; ++r) {
      const SeparationRow& row = separation_rows_[at(r)];
      const int k = kDecision + r;
      qp.lbA[k] = -SeparationProblem::kInf();
      if (row.neighbour < 0) {
        // Unused: the unit row of sigma, never active (a structured row, O(1) in the solver).
        if (row_used_[at(r)]) {
          qp.A.row(k).setZero();
          qp.A(k, kSlack) = 1.0;
          row_used_[at(r)] = false;
        }
        qp.ubA[k] = SeparationProblem::kInf();
        continue;
      }
      row_used_[at(r)] = true;
      const int s = row.step;
      for (int i = 0; i < Nc; ++i) {
        const Eigen::Matrix<double, 1, kInputDim> a =
            i < s ? Eigen::Matrix<double, 1, kInputDim>(row.normal.transpose() * step_[at(s - i)].template topRows<2>())
                  : Eigen::Matrix<double, 1, kInputDim>::Zero();
        for (int c = 0; c < kInputDim; ++c) qp.A(k, kInputDim * i + c) = a[c];
      }
      qp.A(k, kSlack) = -row.weight;
      qp.ubA[k] = row.offset_m - row.normal.dot(free_[at(s)].template head<2>() + correction_m_[at(s)]);
    }
  }

  /// After a solve with rows whose slack sigma is positive: the rows of every neighbour with an
  /// active row (those that set sigma) are held hard at the violation they reached, ubA + w sigma
  /// without the slack (the first solution keeps them, so the next QP is feasible), and the next
  /// solve's slack answers only for the other neighbours' rows. Without this, one
  /// neighbour the vessel cannot keep clear of (a leader coming head-on) loosened every other
  /// neighbour's rows by w sigma too: 20 m at h = 0.2 s, and two followers collided (docs/separation.md).
  /// Returns how many neighbours were held so (0: no active row found, nothing changed).
  int relax_binding_neighbours(double sigma) {
    std::array<bool, static_cast<std::size_t>(kMaxNeighbours)> binding{};
    std::array<bool, static_cast<std::size_t>(kMaxNeighbours)> with_rows{};
    const typename SeparationSolver::WorkingSet& ws = separation_solver_.working_set();
    for (int r = 0; r < kSeparationRows; ++r) {
      const SeparationRow& row = separation_rows_[at(r)];
      if (row.neighbour < 0) continue;
      with_rows[at(row.neighbour)] = true;
      if (ws.side[at(kSeparationDecision + kDecision + r)] != qp::QpActive::kInactive) binding[at(row.neighbour)] = true;
    }
    int count = 0;
    int others = 0;
    for (int j = 0; j < kMaxNeighbours; ++j) {
      count += binding[at(j)] ? 1 : 0;
      others += with_rows[at(j)] && !binding[at(j)] ? 1 : 0;
    }
    if (count == 0 || others == 0) return 0;  // nothing else the slack loosens
    for (int r = 0; r < kSeparationRows; ++r) {
      SeparationRow& row = separation_rows_[at(r)];
      if (row.neighbour < 0 || !binding[at(row.neighbour)]) continue;
      row.relaxed_m = row.weight * sigma + kRelaxationMarginM;
      separation_problem_.ubA[kDecision + r] += row.relaxed_m;
      separation_problem_.A(kDecision + r, kSlack) = 0.0;  // held hard there: the first solution keeps it
    }
    return count;
  }

  /// The relaxation of relax_binding_neighbours() undone: the first QP with rows again.
  void undo_relaxation() {
    for (int r = 0; r < kSeparationRows; ++r) {
      SeparationRow& row = separation_rows_[at(r)];
      if (!(row.relaxed_m > 0.0)) continue;
      separation_problem_.ubA[kDecision + r] -= row.relaxed_m;
      separation_problem_.A(kDecision + r, kSlack) = -row.weight;
      row.relaxed_m = 0.0;
    }
  }

  /// Every used separation row holds at U (sigma = 0) within the solver's primal tolerance:
  /// the positions p(s) = free(s) + sum_i S_{s-i} dtau_i (O(Np Nc)), then n' p(s) - offset per row.
  bool separation_rows_hold(const Decision& u) const {
    const std::array<Eigen::Vector2d, Np + 1> p = ltv_positions(u);
    for (int r = 0; r < kSeparationRows; ++r) {
      const SeparationRow& row = separation_rows_[at(r)];
      if (row.neighbour < 0) continue;
      const Eigen::Vector2d at_step = p[at(row.step)] + correction_m_[at(row.step)];
      if (!(row.normal.dot(at_step) - row.offset_m <= settings_.qp.primal_tol)) return false;
    }
    return true;
  }

  /// Warm start of the QP with rows: the previous working set (of whichever QP was solved) moved
  /// one step earlier; sigma at its lower bound unless the previous solve with rows had it free; a
  /// separation row from the same neighbour's row one row step later (the same row when rows
  /// are on every second step or more).
  typename SeparationSolver::WorkingSet separation_warm_start(const NeighbourSet& neighbours) const {
    typename SeparationSolver::WorkingSet ws;
    ws.clear();
    const auto& big = separation_working_set_.side;
    for (int part = 0; part < 2; ++part) {  // bounds, then input rows
      const int small_base = part * kDecision;
      const int big_base = part * kSeparationDecision;
      for (int i = 0; i + 1 < Nc; ++i) {
        for (int j = 0; j < kInputDim; ++j) {
          const int to = kInputDim * i + j;
          const int from = to + kInputDim;
          ws.side[at(big_base + to)] =
              last_separation_ ? big[at(big_base + from)] : working_set_.side[at(small_base + from)];
        }
      }
    }
    ws.side[at(kSlack)] = last_separation_ ? big[at(kSlack)] : qp::QpActive::kLower;
    if (!last_separation_ || !previous_ids_valid_) return ws;
    constexpr int kSteps = SeparationStepsOf::kCount;
    constexpr int kShift = SeparationStepsOf::kStride == 1 ? 1 : 0;
    const int count = neighbours.count < kMaxNeighbours ? neighbours.count : kMaxNeighbours;
    for (int j = 0; j < count && j < previous_count_; ++j) {
      if (neighbours.items[at(j)].id != previous_ids_[at(j)]) continue;
      for (int t = 0; t + kShift < kSteps; ++t) {
        const int base = kSeparationDecision + kDecision + j * kSteps;
        ws.side[at(base + t)] = big[at(base + t + kShift)];
      }
    }
    return ws;
  }

  void remember_neighbours(const NeighbourSet& neighbours) {
    previous_count_ = neighbours.count < kMaxNeighbours ? neighbours.count : kMaxNeighbours;
    for (int j = 0; j < previous_count_; ++j) previous_ids_[at(j)] = neighbours.items[at(j)].id;
    previous_ids_valid_ = true;
  }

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

  /// The prediction model A, B, c and its step responses; true when A (and so the condensed
  /// Hessian) is held from an earlier step (PredictionReuse).
  bool prediction_model(const State& chi, const Input& tau_prev, const Reference& ref, const Disturbance& d_hat,
                        bool terminal_recomputed) {
    const double h = settings_.period_s;
    b_ = h * input_jacobian_;
    bool held = false;
    if (settings_.linearization == Linearization::kCurrentState) {
      const State lin = linearization_point(chi);
      if (prediction_reuse_applies()) {
        held = held_prediction_model(lin, ref.chi[0][kPsi], terminal_recomputed);
      } else {
        a_ = StateMatrix::Identity() + h * vessel_state_jacobian(params_, lin);
        ::usv::mpc::step_responses<Np>(a_, b_, step_);
      }
      const State c = lin + h * vessel_dynamics(params_, lin, tau_prev, d_hat) - a_ * lin - b_ * tau_prev;
      c_.fill(c);
    } else {
      a_ = StateMatrix::Identity() + h * vessel_state_jacobian(params_, linearization_point(ref.chi[0]));
      for (int s = 0; s <= Np; ++s) {
        const State& xd = ref.chi[s];
        c_[s] = xd + h * vessel_dynamics(params_, xd, ref.tau[s], d_hat) - a_ * xd - b_ * ref.tau[s];
      }
      ::usv::mpc::step_responses<Np>(a_, b_, step_);
    }
    return held;
  }

  bool prediction_reuse_applies() const {
    return settings_.prediction_reuse.enabled && settings_.q_diagonal[kX] == settings_.q_diagonal[kY];
  }

  /// A = T A_held T' and S_n = T S_held_n at the current heading (heading_rotation.hpp), A_held the
  /// Jacobian at the held point with psi = 0, formed again when the point has moved beyond the
  /// tolerances or the terminal ingredients (in H) were recomputed. True when held.
  bool held_prediction_model(const State& lin, double terminal_psi_rad, bool terminal_recomputed) {
    State key = lin;
    key[kX] = 0.0;
    key[kY] = 0.0;
    key[kPsi] = 0.0;
    const double relative_rad = terminal_psi_rad - lin[kPsi];
    const bool held = held_valid_ && !terminal_recomputed && held_key_close(key, relative_rad);
    if (!held) {
      held_a_ = StateMatrix::Identity() + settings_.period_s * vessel_state_jacobian(params_, key);
      ::usv::mpc::step_responses<Np>(held_a_, b_, held_step_);
      held_key_ = key;
      held_relative_heading_rad_ = relative_rad;
      held_valid_ = true;
    }
    const HeadingRotation t = HeadingRotation::of(lin[kPsi]);
    a_ = held_a_;
    rotate_rows_xy(a_, t);
    rotate_cols_xy(a_, t);
    for (int n = 0; n <= Np; ++n) {
      step_[at(n)] = held_step_[at(n)];
      rotate_rows_xy(step_[at(n)], t);
    }
    return held;
  }

  bool held_key_close(const State& key, double relative_rad) const {
    const PredictionReuse& tol = settings_.prediction_reuse;
    const State d = (key - held_key_).cwiseAbs();
    return d[kU] <= tol.speed_mps && d[kV] <= tol.speed_mps && d[kP] <= tol.rate_radps && d[kR] <= tol.rate_radps &&
           d[kPhi] <= tol.roll_rad && std::fabs(relative_rad - held_relative_heading_rad_) <= tol.heading_rad;
  }

  /// H (unless held, then it is the last step's, bit for bit), g and the bounds of today's QP.
  void condense(const State& chi, const Input& tau_prev, const Reference& ref, bool hessian_held) {
    free_[0] = chi;
    for (int s = 0; s < Np; ++s) free_[at(s + 1)] = a_ * free_[at(s)] + b_ * tau_prev + c_[at(s)];
    std::array<State, Np + 1> free_error;
    for (int s = 0; s <= Np; ++s) free_error[at(s)] = free_[at(s)] - ref.chi[at(s)];
    if (!hessian_held) {
      condensed_hessian<Np, Nc>(step_, settings_.q_diagonal, settings_.r_diagonal, terminal_weight_, problem_.H);
    }
    condensed_gradient<Np, Nc>(step_, settings_.q_diagonal, terminal_weight_, free_error, tau_prev - ref.tau[Np - 1],
                               problem_.g);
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
  // The held prediction model (PredictionReuse): its point (x, y, psi = 0), A and step responses at it.
  bool held_valid_ = false;
  State held_key_ = State::Zero();
  double held_relative_heading_rad_ = 0.0;                    ///< terminal heading - heading at the point
  StateMatrix held_a_ = StateMatrix::Identity();              ///< A at held_key_, 8 x 8
  StepResponses held_step_{};                                 ///< S_n of held_a_, 8 x 3 each
  Problem problem_;
  Solver solver_;
  typename Solver::WorkingSet working_set_;
  std::array<State, Np + 2> predicted_states_{};
  std::array<Input, Np + 1> predicted_inputs_{};
  Decision last_decision_ = Decision::Zero();                 ///< U of the last step
  bool has_plan_ = false;                                     ///< predicted_states_ hold a plan (not after reset())
  std::array<Eigen::Vector2d, Np + 2> predicted_positions_m_{};  ///< the plan rolled out through the model
  std::array<Eigen::Vector2d, Np + 1> correction_m_{};       ///< model - LTV positions at the shifted plan
  // Separation (docs/separation.md).
  SeparationRows separation_rows_{};
  std::array<bool, static_cast<std::size_t>(kSeparationRows)> row_used_{};  ///< A holds a separation row there
  SeparationProblem separation_problem_;
  SeparationSolver separation_solver_;
  typename SeparationSolver::WorkingSet separation_working_set_;
  bool last_separation_ = false;                              ///< the last solve was the QP with rows
  bool separation_built_ = false;                             ///< separation_problem_ is the last step's
  bool previous_ids_valid_ = false;
  int previous_count_ = 0;
  std::array<std::uint8_t, static_cast<std::size_t>(kMaxNeighbours)> previous_ids_{};
  std::uint32_t yielding_ = 0;                                ///< a leader: ids it yields to (hysteresis)
};

// Out of the class body, so that a translation unit that sees an `extern template` below does not
// compile the controller again.
template <int Np, int Nc>
MpcStepReport QihMpc<Np, Nc>::step_impl(const State& chi, const Input& tau_prev, const Reference& ref_in,
                                        const Disturbance& d_hat, const NeighbourSet* neighbours) {
  MpcStepReport report;
  // The desired heading on the branch nearest the vessel's, so errors are wrapped.
  Reference ref = ref_in;
  const double turns = std::round((chi[kPsi] - ref.chi[0][kPsi]) / (2.0 * kPi));
  for (State& x : ref.chi) x[kPsi] += 2.0 * kPi * turns;

  terminal_ingredients(ref, report);
  report.model_held = prediction_model(chi, tau_prev, ref, d_hat, report.terminal_recomputed);
  condense(chi, tau_prev, ref, report.model_held);

  int rows = 0;
  if (neighbours != nullptr && neighbours->count > 0) {
    std::array<Eigen::Vector2d, Np + 1> plan;
    own_plan(chi, tau_prev, d_hat, plan);
    rows = build_separation_rows<Np>(settings_.separation, chi.template head<2>(), plan, settings_.period_s,
                                     *neighbours, separation_rows_, yielding_);
  }
  bool solved = false;
  Decision u = Decision::Zero();
  if (rows == 0) {
    // Today's QP, exactly (no neighbour in range).
    solved = solver_.solve(problem_, shifted_working_set(), settings_.qp) == qp::QpStatus::kOptimal;
    report.qp_status = solver_.status();
    report.qp_iterations = solver_.iterations();
    if (solved) {
      u = solver_.x();
      working_set_ = solver_.working_set();
    }
    last_separation_ = false;
  } else {
    separation_built_ = false;
    report.separation_rows = rows;
    // Today's QP first: when its solution keeps every separation row, it is also the solution of
    // the QP with rows (sigma = 0, the rows inactive, sigma's multiplier rho >= 0): exact, and the
    // common case of a fleet in formation (rows in range, none active).
    const bool plain = solver_.solve(problem_, shifted_working_set(), settings_.qp) == qp::QpStatus::kOptimal;
    report.qp_iterations = solver_.iterations();
    if (plain && separation_rows_hold(solver_.x())) {
      solved = true;
      report.qp_status = solver_.status();
      u = solver_.x();
      working_set_ = solver_.working_set();
      last_separation_ = false;
      remember_neighbours(*neighbours);
    }
  }
  if (rows > 0 && !solved) {
    report.separation_qp_solved = true;
    separation_qp();
    const typename SeparationSolver::WorkingSet warm = separation_warm_start(*neighbours);
    solved = separation_solver_.solve(separation_problem_, warm, settings_.qp) == qp::QpStatus::kOptimal;
    report.qp_status = separation_solver_.status();
    report.qp_iterations += separation_solver_.iterations();
    remember_neighbours(*neighbours);
    if (solved) report.separation_slack = separation_solver_.x()[kSlack];
    if (solved && report.separation_slack > settings_.qp.primal_tol) {
      report.separation_relaxed_neighbours = relax_binding_neighbours(report.separation_slack);
      if (report.separation_relaxed_neighbours > 0) {
        const typename SeparationSolver::WorkingSet first = separation_solver_.working_set();
        solved = separation_solver_.solve(separation_problem_, first, settings_.qp) == qp::QpStatus::kOptimal;
        report.qp_iterations += separation_solver_.iterations();
        if (!solved) {
          // Not solved (the held rows' boundary can be degenerate): the first solution, again.
          undo_relaxation();
          report.separation_relaxed_neighbours = 0;
          solved = separation_solver_.solve(separation_problem_, first, settings_.qp) == qp::QpStatus::kOptimal;
          report.qp_iterations += separation_solver_.iterations();
        }
        report.qp_status = separation_solver_.status();
      }
    }
    if (solved) {
      const typename SeparationSolver::VectorN& x = separation_solver_.x();
      u = x.template head<kDecision>();
      separation_working_set_ = separation_solver_.working_set();
      for (int r = 0; r < kSeparationRows; ++r) {
        const int i = kSeparationDecision + kDecision + r;
        report.separation_active += separation_working_set_.side[at(i)] != qp::QpActive::kInactive ? 1 : 0;
      }
      // Today's QP keeps a warm start of the same bounds and input rows.
      for (int i = 0; i < kDecision; ++i) {
        working_set_.side[at(i)] = separation_working_set_.side[at(i)];
        working_set_.side[at(kDecision + i)] = separation_working_set_.side[at(kSeparationDecision + i)];
      }
    }
    last_separation_ = solved;
  }
  if (solved) {
    report.dtau = u.template head<kInputDim>();
    report.tau = tau_prev + report.dtau;
  } else {
    // Terminal law dtau = K xi at the current point, within the limits.
    working_set_.clear();
    separation_working_set_.clear();
    Eigen::Matrix<double, kXiDim, 1> xi0;
    xi0 << chi - ref.chi[0], tau_prev - ref.tau[0];
    xi0[kPsi] = wrap_angle_rad(xi0[kPsi]);
    report.tau = apply_input_limits(settings_.limits, tau_prev + gain_ * xi0, tau_prev);
    report.dtau = report.tau - tau_prev;
    report.fallback = true;
    u.template head<kInputDim>() = report.dtau;
  }
  predict(tau_prev, u, ref);
  rollout_positions(chi, tau_prev, u, d_hat, predicted_positions_m_);
  last_decision_ = u;
  has_plan_ = true;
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
