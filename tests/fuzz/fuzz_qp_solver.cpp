// Fuzz target: the dense dual active-set QP solver usv::qp::QpSolver<N, M> (control/qp, docs/qp.md)
// at <4, 3> and <8, 6>, on problems decoded from the input: any doubles (NaN, +-inf, huge, tiny,
// subnormal), indefinite or singular H, non-symmetric H, inconsistent bounds, dependent rows,
// cumulative-sum rows (the structured path), warm starts from arbitrary working sets, tiny and
// out-of-range iteration caps.
//
// Input: [size][flags][settings byte][numbers...][warm-start bytes]; a number is a tag byte plus
// 0, 1, 2 or 8 bytes (small fractions, small integers, special values, m * 10^e, raw doubles),
// zero once the input is exhausted. See decode_problem().
//
// Checked on every solve:
//  - the status is one of the six; `invalid` exactly when the data break the documented validation
//    (a non-finite entry of H, g or A, a NaN bound, lb > ub, a lower bound at +inf or an upper at -inf);
//  - not_convex / ill_conditioned / invalid: zero x and multipliers, an empty working set, NaN objective;
//  - optimal: every bound and row holds within primal_tol at the returned x;
//  - iterations within the documented bound (cap + 2 passes, each at most N + 2 dependent rounds);
//  - no heap allocation inside solve (tests/support alloc_counter: operator new under ASan; and
//    Eigen's EIGEN_RUNTIME_NO_MALLOC guard);
// and, when the problem is in the checked regime (H exactly symmetric, every entry of H, g, A and
// every finite bound of magnitude <= 1e6, eigenvalues of H >= 1e-6 and cond(H) <= 1e8 by an
// independent eigen-decomposition; qp_types.hpp: the defaults suit entries of order 1e-3..1e3):
//  - not_convex and ill_conditioned never happen; with no finite constraint the status is optimal;
//  - optimal: x, multipliers and objective finite; KKT holds with relative tolerances
//    (kkt_violation() below); a second, warm solve from the returned working set that is also
//    optimal has the same objective (within the first-order effect of the primal tolerances).
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "alloc_counter.hpp"
#include "fuzz_support.hpp"
#include "qp/qp_solver.hpp"

namespace {

using namespace usv::qp;
using usv::fuzz::ByteReader;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTiny = 1e-290;
constexpr double kSpecial[16] = {0.0,   1.0,   -1.0,  kInf, -kInf, std::numeric_limits<double>::quiet_NaN(),
                                 1e6,   -1e6,  1e-6,  1e-12, 1e12,
                                 std::numeric_limits<double>::max(), std::numeric_limits<double>::denorm_min(),
                                 -0.0,  0.5,   1e300};

// One number: tag >> 5 picks the kind (0-2 small fractions k/8, 3 small integers, 4 special values,
// 5 m * 10^(e - 16) with a 16-bit m, 6-7 any raw double).
double number(ByteReader& in) {
  const std::uint8_t tag = in.byte();
  switch (tag >> 5) {
    case 0:
    case 1:
    case 2: return static_cast<double>(static_cast<std::int8_t>(in.byte())) / 8.0;
    case 3: return static_cast<double>(static_cast<std::int8_t>(in.byte()));
    case 4: return kSpecial[tag & 15u];
    case 5: return static_cast<double>(in.raw<std::int16_t>()) * std::pow(10.0, static_cast<int>(tag & 31u) - 16);
    default: return in.raw<double>();
  }
}

struct Case {
  bool warm = false;
  bool resolve = false;
  QpSettings settings;
};

// flags: bits 0-1 H form (0 symmetric from the lower triangle, 1 L L' + diag, 2 diagonal,
// 3 every entry independent: not symmetric), bit 2 sort each bound pair, bit 3 rows as cumulative
// sums where a row byte says so, bit 4 warm start, bit 5 re-solve warm. settings byte: bits 0-1
// (0 defaults, 1 cap 0..7, 2 cap from a raw int32, 3 cycle guard 0..3).
template <int N, int M>
void decode_problem(ByteReader& in, QpProblem<N, M>& qp, QpWorkingSet<N, M>& warm, Case& c) {
  const std::uint8_t flags = in.byte();
  const std::uint8_t settings = in.byte();
  switch (settings & 3u) {
    case 1: c.settings.max_iterations = in.byte() % 8; break;
    case 2: c.settings.max_iterations = in.raw<std::int32_t>(); break;
    case 3: c.settings.cycle_guard = in.byte() % 4; break;
    default: break;
  }
  switch (flags & 3u) {
    case 0:
      for (int i = 0; i < N; ++i)
        for (int j = 0; j <= i; ++j) qp.H(i, j) = qp.H(j, i) = number(in);
      break;
    case 1: {
      Eigen::Matrix<double, N, N> l = Eigen::Matrix<double, N, N>::Zero();
      for (int i = 0; i < N; ++i)
        for (int j = 0; j <= i; ++j) l(i, j) = number(in);
      qp.H = l * l.transpose();
      for (int i = 0; i < N; ++i) qp.H(i, i) += std::fabs(number(in));
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < i; ++j) qp.H(j, i) = qp.H(i, j);
      break;
    }
    case 2:
      qp.H.setZero();
      for (int i = 0; i < N; ++i) qp.H(i, i) = number(in);
      break;
    default:
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) qp.H(i, j) = number(in);
      break;
  }
  for (int i = 0; i < N; ++i) qp.g(i) = number(in);
  const bool sort = (flags & 4u) != 0;
  for (int i = 0; i < N; ++i) {
    qp.lb(i) = number(in);
    qp.ub(i) = number(in);
    if (sort && qp.lb(i) > qp.ub(i)) std::swap(qp.lb(i), qp.ub(i));
  }
  for (int r = 0; r < M; ++r) {
    const std::uint8_t kind = (flags & 8u) ? in.byte() : 0x80;
    if (kind & 0x80u) {
      for (int j = 0; j < N; ++j) qp.A(r, j) = number(in);
    } else {
      // Cumulative row: an earlier row (or none) plus one unit vector.
      const int parent = static_cast<int>(kind % static_cast<unsigned>(r + 1)) - 1;
      const int unit = static_cast<int>((kind >> 3) % static_cast<unsigned>(N));
      if (parent >= 0) {
        qp.A.row(r) = qp.A.row(parent);
      } else {
        qp.A.row(r).setZero();
      }
      qp.A(r, unit) += 1.0;
    }
    qp.lbA(r) = number(in);
    qp.ubA(r) = number(in);
    if (sort && qp.lbA(r) > qp.ubA(r)) std::swap(qp.lbA(r), qp.ubA(r));
  }
  c.warm = (flags & 16u) != 0;
  c.resolve = (flags & 32u) != 0;
  static constexpr QpActive kSides[4] = {QpActive::kInactive, QpActive::kLower, QpActive::kUpper, QpActive::kEquality};
  for (auto& side : warm.side) side = c.warm ? kSides[in.byte() % 4u] : QpActive::kInactive;
}

bool finite_all(const double* p, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(p[i])) return false;
  return true;
}

// The documented validation (docs/qp.md, step 1).
template <int N, int M>
bool valid(const QpProblem<N, M>& qp) {
  if (!finite_all(qp.H.data(), N * N) || !finite_all(qp.g.data(), N)) return false;
  if (M > 0 && !finite_all(qp.A.data(), M * N)) return false;
  auto pair_ok = [](double lo, double hi) { return lo <= hi && lo != kInf && hi != -kInf; };
  for (int i = 0; i < N; ++i)
    if (!pair_ok(qp.lb(i), qp.ub(i))) return false;
  for (int r = 0; r < M; ++r)
    if (!pair_ok(qp.lbA(r), qp.ubA(r))) return false;
  return true;
}

// The regime where KKT is checked: see the file comment. Sets the eigenvalue range of H.
template <int N, int M>
bool checked_regime(const QpProblem<N, M>& qp, double& lambda_min) {
  if (!valid(qp)) return false;
  if (!(qp.H == qp.H.transpose())) return false;
  auto small = [](double v) { return std::fabs(v) <= 1e6; };
  for (int i = 0; i < N * N; ++i)
    if (!small(qp.H.data()[i])) return false;
  for (int i = 0; i < N; ++i) {
    if (!small(qp.g(i))) return false;
    if (std::isfinite(qp.lb(i)) && !small(qp.lb(i))) return false;
    if (std::isfinite(qp.ub(i)) && !small(qp.ub(i))) return false;
  }
  for (int r = 0; r < M; ++r) {
    for (int j = 0; j < N; ++j)
      if (!small(qp.A(r, j))) return false;
    if (std::isfinite(qp.lbA(r)) && !small(qp.lbA(r))) return false;
    if (std::isfinite(qp.ubA(r)) && !small(qp.ubA(r))) return false;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> eig(qp.H, Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success) return false;
  lambda_min = eig.eigenvalues()(0);
  const double lambda_max = eig.eigenvalues()(N - 1);
  return lambda_min >= 1e-6 && lambda_max <= 1e8 * lambda_min;
}

// KKT of (x, multipliers) for a problem in the checked regime, tolerances relative to the data:
//  stationarity |H x + g + lb_mult + A' row_mult|_inf <= 1e-6 S, S = max_i (sum_j |H_ij x_j| + |g_i| +
//    |lb_mult_i| + sum_r |A_ri row_mult_r|): the scale of the terms that cancel;
//  primal: each constraint value v within [lo - t, hi + t], t = 1e-9 (primal_tol) + 1e-6 (|bound| +
//    sum_j |a_j x_j| + sum_j |a_j| X), X = |x|_inf + (|g|_inf + |A' mult|_inf) / lambda_min(H) the
//    scale of x and of its error (x = -H^-1 (g + Abar' mult));
//  dual sign and complementarity: a multiplier beyond 1e-6 S + 1e-12 in magnitude is positive only
//    at a finite upper side it sits on (within t) and negative only at a finite lower side.
// Every tolerance also has an absolute floor kTiny: relative accuracy is lost among subnormals.
// Returns a description of the first violation, or nullptr. Sets `objective_tol`, how far the
// objective of another point that passes these tests may lie: 1e-6 (1/2 |x|'|H||x| + |g|'|x|) +
// sum_i 2 |mult_i| t_i (the first-order change, mult' (Abar dx), over the primal tolerances).
template <int N, int M>
const char* kkt_violation(const QpProblem<N, M>& qp, const QpSolver<N, M>& s, double lambda_min, double& objective_tol) {
  using VecN = Eigen::Matrix<double, N, 1>;
  const VecN& x = s.x();
  const VecN& lb_mult = s.bound_multipliers();
  const Eigen::Matrix<double, M, 1>& row_mult = s.row_multipliers();
  if (!x.allFinite() || !lb_mult.allFinite() || !row_mult.allFinite()) return "non-finite solution or multipliers";
  if (!std::isfinite(s.objective())) return "non-finite objective";

  VecN at_mult = lb_mult;
  VecN at_mult_abs = lb_mult.cwiseAbs();
  if constexpr (M > 0) {
    at_mult += qp.A.transpose() * row_mult;
    at_mult_abs += qp.A.cwiseAbs().transpose() * row_mult.cwiseAbs();
  }
  const VecN residual = qp.H * x + qp.g + at_mult;
  const VecN term_abs = qp.H.cwiseAbs() * x.cwiseAbs() + qp.g.cwiseAbs() + at_mult_abs;
  const double scale_s = term_abs.maxCoeff();
  if (!(residual.cwiseAbs().maxCoeff() <= 1e-6 * scale_s + kTiny)) return "stationarity";

  const double scale_x =
      x.cwiseAbs().maxCoeff() + (qp.g.cwiseAbs().maxCoeff() + at_mult_abs.maxCoeff()) / lambda_min;
  const double dual_tol = 1e-6 * scale_s + 1e-12;
  const char* bad = nullptr;
  double first_order = 0.0;
  auto check = [&](double v, double v_abs, double row_abs, double lo, double hi, double mult) {
    const double bound = std::max(std::isfinite(lo) ? std::fabs(lo) : 0.0, std::isfinite(hi) ? std::fabs(hi) : 0.0);
    const double t = 1e-9 + 1e-6 * (bound + v_abs + row_abs * scale_x);
    first_order += 2.0 * std::fabs(mult) * t;
    if (!(v >= lo - t && v <= hi + t)) bad = bad ? bad : "primal feasibility";
    if (mult > dual_tol && !(std::isfinite(hi) && v >= hi - t)) bad = bad ? bad : "positive multiplier off its upper side";
    if (mult < -dual_tol && !(std::isfinite(lo) && v <= lo + t)) bad = bad ? bad : "negative multiplier off its lower side";
  };
  for (int i = 0; i < N; ++i) check(x(i), std::fabs(x(i)), 1.0, qp.lb(i), qp.ub(i), lb_mult(i));
  for (int r = 0; r < M; ++r) {
    const double v = qp.A.row(r).dot(x);
    check(v, qp.A.row(r).cwiseAbs().dot(x.cwiseAbs()), qp.A.row(r).cwiseAbs().sum(), qp.lbA(r), qp.ubA(r),
          row_mult(r));
  }
  if (bad) return bad;

  const double f = 0.5 * x.dot(qp.H * x) + qp.g.dot(x);
  const double f_scale = 0.5 * x.cwiseAbs().dot(qp.H.cwiseAbs() * x.cwiseAbs()) + qp.g.cwiseAbs().dot(x.cwiseAbs());
  objective_tol = 1e-6 * f_scale + first_order + kTiny;
  if (!(std::fabs(s.objective() - f) <= 1e-9 * f_scale + kTiny)) return "objective() is not 1/2 x'Hx + g'x";
  return nullptr;
}

// Prints the problem and the solver's result (before a failed check, for triage).
template <int N, int M>
void dump(const QpProblem<N, M>& qp, const QpSolver<N, M>& s, const char* what) {
  const Eigen::IOFormat fmt(17, 0, " ", "\n", "  ", "");
  std::fprintf(stderr, "---- %s: QpSolver<%d, %d>, status %s, %d iterations, objective %.17g\n", what, N, M,
               to_string(s.status()), s.iterations(), s.objective());
  auto put = [&](const char* name, const auto& m) {
    std::ostringstream o;
    o << m.format(fmt);
    std::fprintf(stderr, "%s\n%s\n", name, o.str().c_str());
  };
  put("H", qp.H);
  put("g'", qp.g.transpose());
  put("lb'", qp.lb.transpose());
  put("ub'", qp.ub.transpose());
  if constexpr (M > 0) {
    put("A", qp.A);
    put("lbA'", qp.lbA.transpose());
    put("ubA'", qp.ubA.transpose());
    put("row multipliers'", s.row_multipliers().transpose());
  }
  put("x'", s.x().transpose());
  put("bound multipliers'", s.bound_multipliers().transpose());
  std::fprintf(stderr, "working set:");
  for (const QpActive a : s.working_set().side) std::fprintf(stderr, " %d", static_cast<int>(a));
  std::fprintf(stderr, "\n");
}

// The counter must see an operator new made here, or "solve allocated nothing" would prove nothing.
bool counter_counts() {
  usv::test::AllocationCounter counter;
  void* p = ::operator new(16);
  ::operator delete(p);
  return counter.allocations() == 1 && counter.deallocations() == 1;
}

template <int N, int M>
QpStatus solve_checked(QpSolver<N, M>& solver, const QpProblem<N, M>& qp, const QpWorkingSet<N, M>* warm,
                       const QpSettings& settings) {
  static const bool counting = counter_counts();
  FUZZ_CHECK(counting, "the allocation counter counts operator new");
  usv::test::AllocationCounter counter;
  Eigen::internal::set_is_malloc_allowed(false);
  const QpStatus s = warm ? solver.solve(qp, *warm, settings) : solver.solve(qp, settings);
  Eigen::internal::set_is_malloc_allowed(true);
  FUZZ_CHECK(counter.allocations() == 0, "solve allocated");

  FUZZ_CHECK(static_cast<unsigned>(s) <= static_cast<unsigned>(QpStatus::kIllConditioned), "a documented status");
  FUZZ_CHECK(s == solver.status(), "status() is the returned status");
  FUZZ_CHECK((s == QpStatus::kInvalid) == !valid(qp), "invalid exactly for data the validation refuses");
  if (s == QpStatus::kInvalid || s == QpStatus::kNotConvex || s == QpStatus::kIllConditioned) {
    FUZZ_CHECK(solver.x().isZero(0.0) && solver.bound_multipliers().isZero(0.0), "zero x on a refused problem");
    if constexpr (M > 0) FUZZ_CHECK(solver.row_multipliers().isZero(0.0), "zero row multipliers");
    FUZZ_CHECK(solver.working_set().size() == 0, "cleared working set on a refused problem");
    FUZZ_CHECK(std::isnan(solver.objective()), "NaN objective on a refused problem");
  }
  if (s == QpStatus::kOptimal) {
    const Eigen::Matrix<double, M, 1> ax = qp.A * solver.x();
    bool feasible = true;
    for (int i = 0; i < N; ++i) {
      feasible = feasible && solver.x()(i) - qp.ub(i) <= settings.primal_tol && qp.lb(i) - solver.x()(i) <= settings.primal_tol;
    }
    for (int r = 0; r < M; ++r) {
      // A x by Eigen, not the solver's recursion: allow the rounding of a sum of N terms.
      const double tol = settings.primal_tol + 1e-14 * N * qp.A.row(r).cwiseAbs().dot(solver.x().cwiseAbs());
      feasible = feasible && ax(r) - qp.ubA(r) <= tol && qp.lbA(r) - ax(r) <= tol;
    }
    FUZZ_CHECK(feasible, "optimal: every constraint within primal_tol at x");
  }
  const long cap = std::clamp(settings.max_iterations, 0, QpSolver<N, M>::kIterationHardCap);
  FUZZ_CHECK(solver.iterations() >= 0 && solver.iterations() <= (cap + 2) * (N + 3), "iterations bounded");
  return s;
}

template <int N, int M>
void run(ByteReader& in) {
  static QpProblem<N, M> qp;
  static QpWorkingSet<N, M> warm;
  static QpSolver<N, M> solver;
  qp = QpProblem<N, M>{};
  Case c;
  decode_problem(in, qp, warm, c);

  const QpStatus s = solve_checked(solver, qp, c.warm ? &warm : nullptr, c.settings);
  double lambda_min = 0.0;
  if (!checked_regime(qp, lambda_min)) return;

  if (s == QpStatus::kNotConvex || s == QpStatus::kIllConditioned) {
    dump(qp, solver, to_string(s));
    std::fprintf(stderr, "lambda_min(H) %.17g\n", lambda_min);
    FUZZ_CHECK(false, "not_convex or ill_conditioned for an H with cond <= 1e8");
  }
  bool constrained = false;
  for (int i = 0; i < N; ++i) constrained = constrained || std::isfinite(qp.lb(i)) || std::isfinite(qp.ub(i));
  for (int r = 0; r < M; ++r) constrained = constrained || std::isfinite(qp.lbA(r)) || std::isfinite(qp.ubA(r));
  if (!constrained && s != QpStatus::kOptimal) {
    dump(qp, solver, "not optimal without constraints");
    FUZZ_CHECK(false, "a QP without a finite bound is optimal");
  }
  if (s != QpStatus::kOptimal) return;
  double tol1 = 0.0;
  if (const char* bad = kkt_violation(qp, solver, lambda_min, tol1)) {
    dump(qp, solver, bad);
    FUZZ_CHECK(false, "KKT conditions at an optimal status");
  }
  if (!c.resolve) return;
  static QpSolver<N, M> first;
  first = solver;
  const double f1 = solver.objective();
  const QpWorkingSet<N, M> from = solver.working_set();
  if (solve_checked(solver, qp, &from, c.settings) != QpStatus::kOptimal) return;
  double tol2 = 0.0;
  if (const char* bad = kkt_violation(qp, solver, lambda_min, tol2)) {
    dump(qp, first, "first solve");
    dump(qp, solver, bad);
    FUZZ_CHECK(false, "KKT conditions at an optimal status (warm re-solve)");
  }
  if (!(std::fabs(solver.objective() - f1) <= tol1 + tol2)) {
    dump(qp, first, "first solve");
    dump(qp, solver, "warm re-solve");
    FUZZ_CHECK(false, "warm re-solve reaches the same objective");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  if (in.byte() & 1u) {
    run<8, 6>(in);
  } else {
    run<4, 3>(in);
  }
  return 0;
}
