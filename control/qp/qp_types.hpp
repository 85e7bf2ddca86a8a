#pragma once
/// Plain data types of the QP solver (control/qp): problem, settings, working set, status.
///
/// The problem solved is
///
///     minimize    1/2 x' H x + g' x
///     subject to  lb  <= x   <= ub      (simple bounds, N of them)
///                 lbA <= A x <= ubA     (general rows, M of them)
///
/// with +-infinity allowed in any bound and equality wherever lower == upper.
/// Constraints are numbered 0..N-1 for the bounds on x[0..N-1] and N..N+M-1 for the rows.
#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cstdint>

namespace usv::qp {

/// Outcome of one solve. The values go on the wire (the controller status frame's
/// solver_status, docs/can.md, hal/can/usv.dbc): pinned, never renumbered.
enum class QpStatus : std::uint8_t {
  kOptimal = 0,          ///< KKT point found to the settings' tolerances.
  kInfeasible = 1,       ///< the constraints have no common point (dual unbounded ray found).
  kIterationLimit = 2,   ///< the iteration cap or the cycle guard stopped the solve; see QpSolver::solve.
  kNotConvex = 3,        ///< H is indefinite (or has no positive diagonal entry): see QpSettings::convexity_tol.
  kInvalid = 4,          ///< bad input: a non-finite entry in H, g or A, a NaN bound, lb > ub or lbA > ubA.
  kIllConditioned = 5,   ///< H is singular or too ill-conditioned for double precision (QpSettings::convexity_tol),
                         ///< or the returned point would miss primal_tol: the problem needs rescaling.
};

/// Lower-case name of a status ("optimal", "infeasible", "iteration_limit", "not_convex", "invalid",
/// "ill_conditioned").
/// Returns a pointer to a static string; never null.
const char* to_string(QpStatus status);

/// Which side of a constraint is in the working set.
enum class QpActive : std::int8_t {
  kInactive = 0,  ///< not in the working set.
  kLower = -1,    ///< held at its lower bound (multiplier <= 0).
  kUpper = 1,     ///< held at its upper bound (multiplier >= 0).
  kEquality = 2,  ///< lower == upper; multiplier of either sign.
};

/// Working set over all N + M constraints (bounds first, then rows).
/// Returned by the solver after every solve and accepted as a warm start.
template <int N, int M>
struct QpWorkingSet {
  static constexpr int kConstraints = N + M;  ///< number of entries
  std::array<QpActive, static_cast<std::size_t>(N + M)> side{};  ///< per constraint, (N + M)

  /// Marks every constraint inactive (a cold start).
  void clear() { side.fill(QpActive::kInactive); }
  /// Number of constraints that are not inactive.
  int size() const {
    return static_cast<int>(std::count_if(side.begin(), side.end(), [](QpActive s) { return s != QpActive::kInactive; }));
  }
};

/// The data of one QP. Dense, fixed size, column-major Eigen storage; H must be symmetric
/// (the solver reads its lower triangle only).
template <int N, int M>
struct QpProblem {
  static_assert(N >= 1, "at least one variable");
  static_assert(M >= 0, "row count must be non-negative");
  Eigen::Matrix<double, N, N> H = Eigen::Matrix<double, N, N>::Identity();  ///< Hessian, N x N, SPD
  Eigen::Matrix<double, N, 1> g = Eigen::Matrix<double, N, 1>::Zero();      ///< linear term, N
  Eigen::Matrix<double, N, 1> lb = Eigen::Matrix<double, N, 1>::Constant(-kInf());  ///< lower bounds on x, N
  Eigen::Matrix<double, N, 1> ub = Eigen::Matrix<double, N, 1>::Constant(kInf());   ///< upper bounds on x, N
  Eigen::Matrix<double, M, N> A = Eigen::Matrix<double, M, N>::Zero();              ///< rows, M x N
  Eigen::Matrix<double, M, 1> lbA = Eigen::Matrix<double, M, 1>::Constant(-kInf());  ///< row lower bounds, M
  Eigen::Matrix<double, M, 1> ubA = Eigen::Matrix<double, M, 1>::Constant(kInf());   ///< row upper bounds, M

  /// +infinity, for unbounded sides.
  static constexpr double kInf() { return __builtin_huge_val(); }
};

/// Tolerances and caps of one solve. The defaults suit well-scaled problems (entries of H,
/// A and the bounds of order 1e-3..1e3).
struct QpSettings {
  /// Cap on active-set changes (each addition or removal counts one). Clamped to [0, 100000].
  int max_iterations = 1000;
  /// A constraint counts as violated when it exceeds its bound by more than this (units of the row).
  double primal_tol = 1e-9;
  /// An inequality multiplier counts as having the wrong sign below -dual_tol.
  double dual_tol = 1e-12;
  /// A working-set pivot below pivot_tol * (its Gram diagonal) marks linear dependence.
  double pivot_tol = 1e-11;
  /// H counts as positive definite when every LDL' pivot of its factor exceeds convexity_tol *
  /// max(diag H). When one does not, H + delta I with delta = 16 (convexity_tol + N eps) max(diag H)
  /// is factored too: not_convex when that fails as well (an eigenvalue of H below about -delta, or
  /// no positive diagonal entry), else ill_conditioned (H is positive semidefinite to within delta:
  /// singular, or a condition number beyond about 1 / convexity_tol).
  double convexity_tol = 1e-14;
  /// Consecutive additions without strict dual-objective increase before the cycle guard stops.
  int cycle_guard = 16;
};

}  // namespace usv::qp
