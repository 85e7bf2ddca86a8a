#pragma once
/// Dense dual active-set QP solver (Goldfarb-Idnani family, in the form of DAQP).
///
/// One `QpSolver<N, M>` object is the whole workspace: factors, Gram matrix, working set
/// and results live in fixed-size members; `solve` never allocates, never throws and every loop
/// has a compile-time or settings-given bound. See docs/qp.md for the method.
///
/// Method in brief. With the constraint normals stacked as Abar = [I; A] ((N + M) x N), the
/// solver factors H once per solve (hessian_factor.hpp: Cholesky, or the sweep's -H^-1; their
/// pivots double as the convexity test), forms rows of the Gram matrix G = Abar H^-1 Abar'
/// ((N + M) x (N + M)) as needed, and then works in constraint space: for a working set W it
/// keeps the factor of the oriented G_WW and updates it per added or removed constraint
/// (working_set_factor.hpp). Rows of A that are cumulative sums (row_structure.hpp) give their
/// Gram entries in O(1) each.
///
/// Gram rows: from N = 40 up (kRowsFromFactor), a solve that starts with at most kLazyGramLimit
/// working-set entries computes each row it touches from the Cholesky factor, H^-1 abar_i by two
/// triangular solves (O(N^2) a row), so a solve with few active-set changes never forms H^-1
/// (N^3 / 2). A larger warm start, and every solve below N = 40, sweeps H up front and takes the
/// first N columns of every row from -H^-1.
///
/// Shortcut: when the unconstrained minimizer -H^-1 g satisfies every bound and row of a warm
/// solve with an empty working set, it is the solution of the strictly convex QP (zero
/// multipliers) and no Gram row is formed: the common step of a tracking MPC.
#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "qp/hessian_factor.hpp"
#include "qp/qp_kernels.hpp"
#include "qp/qp_types.hpp"
#include "qp/row_structure.hpp"
#include "qp/working_set_factor.hpp"

namespace usv::qp {

/// The QP workspace and solver for N variables and M general rows (see qp_types.hpp).
/// Size: about 8 ((N + M)^2 + 6 N^2 + 2 M N) bytes; keep it static or as a long-lived member.
/// Not thread-safe: one object per concurrent solve.
template <int N, int M>
class QpSolver {
 public:
  static constexpr int kVars = N;             ///< variables
  static constexpr int kRows = M;             ///< general rows
  static constexpr int kConstraints = N + M;  ///< bounds + rows
  static constexpr int kMaxActive = N;        ///< at most N linearly independent constraints
  static constexpr int kIterationHardCap = 100000;  ///< upper clamp of QpSettings::max_iterations

  using Problem = QpProblem<N, M>;        ///< problem data type
  using WorkingSet = QpWorkingSet<N, M>;  ///< working-set type
  using VectorN = Eigen::Matrix<double, N, 1>;  ///< N-vector
  using VectorM = Eigen::Matrix<double, M, 1>;  ///< M-vector

  /// Cold solve (empty initial working set). Returns the status, also kept in status().
  /// Cost: O(N^3) setup (a factor of H), O((N + M) N) Gram columns for structured rows
  /// (O(M N^2 + (N + M) M_dense N) for dense rows), then O((N + M) |W| + |W|^2) per iteration.
  QpStatus solve(const Problem& qp, const QpSettings& settings = QpSettings{});

  /// Warm solve: starts from `warm` (typically working_set() of the previous solve).
  /// Entries that are inconsistent with `qp` (an infinite active bound, `equality` on a
  /// constraint whose bounds differ) or linearly dependent on earlier entries are dropped.
  /// The result does not depend on `warm` beyond ties; only the iteration count does.
  QpStatus solve(const Problem& qp, const WorkingSet& warm, const QpSettings& settings = QpSettings{});

  /// Status of the last solve.
  QpStatus status() const { return status_; }
  /// Primal solution of the last solve (N). optimal: the minimizer. iteration_limit or
  /// infeasible: the last iterate, H^-1-projection of the unconstrained minimizer onto the
  /// final working set (possibly primal infeasible; its multipliers satisfy stationarity but may
  /// have the wrong sign when the stop fell on a pending removal). not_convex/invalid: zero.
  const VectorN& x() const { return x_; }
  /// Multipliers of the bounds (N): > 0 at an active upper bound, < 0 at an active lower
  /// bound, 0 when inactive, so that H x + g + lambda_bounds + A' lambda_rows = 0 at optimum.
  const VectorN& bound_multipliers() const { return lambda_bounds_; }
  /// Multipliers of the rows (M), same sign convention as bound_multipliers().
  const VectorM& row_multipliers() const { return lambda_rows_; }
  /// Final working set (pass it to the next warm solve). Cleared on not_convex / invalid.
  const WorkingSet& working_set() const { return result_set_; }
  /// Working-set changes (additions + removals) made by the last solve.
  int iterations() const { return iterations_; }
  /// 1/2 x'Hx + g'x at x(); NaN on not_convex / invalid.
  double objective() const { return objective_; }
  /// True when the last iteration_limit status came from the cycle guard, not the cap.
  bool cycle_detected() const { return cycle_detected_; }
  /// Number of rows of the last A recognised as cumulative-sum chains (0..M).
  int structured_rows() const { return rows_.structured_rows(); }
  /// True when the last solve swept H (N < 40, or a warm start of more than kLazyGramLimit
  /// entries), false when it took Gram rows from the Cholesky factor or stopped at the
  /// unconstrained shortcut. A result for tests and benchmarks: the solver never reads it.
  bool inverted_hessian() const { return swept_; }

  /// Gram rows from the Cholesky factor at all (else always from the sweep): one row costs N^2
  /// in short solves whose loop overhead dominates at small N. Measured on the shared QP
  /// sequences (N = 21) the sweep path is faster (cold 8.3 against 10.4 us, warm 4.7 against
  /// 5.8 us), in the MPC (N = 60) the factor path (docs/qp.md).
  static constexpr bool kRowsFromFactor = N >= 40;

  /// Largest warm start whose Gram rows are computed one by one from the Cholesky factor:
  /// kLazyGramLimit rows of N^2 cost about what the sweep's N^3 / 2 does. In the MPC (N = 60)
  /// the row-by-row path was also faster for warm starts of 23 to 35 entries: it touches only the
  /// rows it needs, where the sweep streams 60 x 60 and 120 x 60 matrices (docs/qp.md).
  static constexpr int kLazyGramLimit = N / 2;

 private:
  static constexpr int C = N + M;
  static constexpr std::size_t kN = static_cast<std::size_t>(N);
  static constexpr std::size_t kC = static_cast<std::size_t>(C);
  static constexpr std::size_t kG = kC + 1;  ///< Gram row stride: column N + M is a constant 0
  static constexpr int kPad = N + (N % 2);   ///< N rounded up to even (the factors' vector size)
  using VectorP = Eigen::Matrix<double, kPad, 1>;

  /// How much of a Gram row this solve has formed.
  enum class RowState : std::uint8_t {
    kEmpty,  ///< nothing: columns 0..N-1 come from the Cholesky factor when first needed
    kHead,   ///< columns 0..N-1 (the sweep forms them for every row up front)
    kFull,   ///< every column
  };

  static std::size_t at(int i) { return static_cast<std::size_t>(i); }
  double& gram(int i, int j) { return gram_[at(i) * kG + at(j)]; }
  double* gram_row(int i) { return &gram_[at(i) * kG]; }

  QpStatus solve_impl(const Problem& qp, const QpSettings& settings, bool warm) {
    iterations_ = 0;
    cycle_detected_ = false;
    ws_.clear();
    swept_ = false;
    if (!validate(qp) || !rows_.update(qp.A)) return fail(QpStatus::kInvalid);
    const bool shortcut = warm && warm_.size() == 0;
    const bool from_factor = kRowsFromFactor && !(warm && warm_.size() > kLazyGramLimit);
    if (shortcut || from_factor) {
      if (!cholesky_.factor(qp.H, settings.convexity_tol)) return fail(hessian_failure(qp, settings));
      unconstrained(qp, cholesky_);
      if (shortcut && unconstrained_feasible(settings)) {
        finish_unconstrained(qp);
        if (primal_feasible(settings)) return status_;
        // Refinement moved x past a bound (rounding of an ill-conditioned H): the dual method.
      }
    }
    if (from_factor) {
      row_state_.fill(RowState::kEmpty);
      return dual_solve(qp, settings, warm, cholesky_);
    }
    if (!sweep_.factor(qp.H, settings.convexity_tol)) return fail(hessian_failure(qp, settings));
    swept_ = true;
    build_gram();
    unconstrained(qp, sweep_);
    row_state_.fill(RowState::kHead);
    return dual_solve(qp, settings, warm, sweep_);
  }

  /// The dual iterations and the primal solution, with H^-1 applied by `h_inv` (either factor).
  /// `optimal` only when the returned x itself satisfies every constraint within primal_tol: the
  /// iteration judges feasibility by v = Abar x_unc - G s lambda, differences of terms as large as
  /// |x_unc| whose rounding the returned x does not share. When x misses, the iteration is
  /// re-anchored at x (reanchor()) and continues, at most kReanchors times; a point that still
  /// misses is reported ill_conditioned.
  template <class HInverse>
  QpStatus dual_solve(const Problem& qp, const QpSettings& settings, bool warm, const HInverse& h_inv) {
    if (warm) load_working_set(settings);
    // Bound: kReanchors + 1 rounds of a bounded iterate() and finish().
    for (int round = 0; round <= kReanchors; ++round) {
      iterate(settings);
      finish(qp, h_inv);
      if (status_ != QpStatus::kOptimal || primal_feasible(settings)) return status_;
      reanchor();
    }
    return fail(QpStatus::kIllConditioned);
  }

  /// True when x_ satisfies every bound and row within primal_tol, evaluated at x_ itself (into
  /// v_x_). O(N + M) for cumulative rows, O(N) per dense row. A NaN is a violation.
  bool primal_feasible(const QpSettings& settings) {
    rows_.values(x_.data(), v_x_.data());
    for (int i = 0; i < C; ++i) {
      const double v = v_x_[at(i)];
      if (!(v - hi_[at(i)] <= settings.primal_tol) || !(lo_[at(i)] - v <= settings.primal_tol)) return false;
    }
    return true;
  }

  /// v_unc += Abar x - v(lambda): afterwards the constraint values the iteration computes at the
  /// current multipliers are those of the returned x (in v_x_), and so are the slacks of W.
  void reanchor() {
    constraint_values();
    for (int i = 0; i < C; ++i) v_unc_[at(i)] += v_x_[at(i)] - v_[at(i)];
  }

  /// The status of a Hessian that a factor refused: not_convex or ill_conditioned.
  QpStatus hessian_failure(const Problem& qp, const QpSettings& settings) {
    return classify_failure<N>(qp.H, settings.convexity_tol, cholesky_) == HessianFailure::kIllConditioned
               ? QpStatus::kIllConditioned
               : QpStatus::kNotConvex;
  }

  QpStatus fail(QpStatus status) {
    status_ = status;
    x_.setZero();
    lambda_bounds_.setZero();
    lambda_rows_.setZero();
    result_set_.clear();
    objective_ = __builtin_nan("");
    return status_;
  }

  /// Finite H, g; no NaN bound; lower <= upper; no bound at the wrong infinity (A: RowStructure).
  bool validate(const Problem& qp) {
    if (!detail::all_finite(qp.H.data(), N * N) || !detail::all_finite(qp.g.data(), N)) return false;
    for (int i = 0; i < N; ++i) {
      const double lo = qp.lb(i);
      const double hi = qp.ub(i);
      if (!(lo <= hi) || lo == Problem::kInf() || hi == -Problem::kInf()) return false;
      lo_[at(i)] = lo;
      hi_[at(i)] = hi;
    }
    for (int r = 0; r < M; ++r) {
      const double lo = qp.lbA(r);
      const double hi = qp.ubA(r);
      if (!(lo <= hi) || lo == Problem::kInf() || hi == -Problem::kInf()) return false;
      lo_[at(N + r)] = lo;
      hi_[at(N + r)] = hi;
    }
    return true;
  }

  /// x_unc = -H^-1 g and the constraint values Abar x_unc.
  template <class HInverse>
  void unconstrained(const Problem& qp, const HInverse& h_inv) {
    rhs_.template head<N>() = qp.g;
    h_inv.negative_solve(rhs_, x_unc_);
    rows_.values(x_unc_.data(), v_unc_.data());
  }

  /// True when no bound or row is violated by more than primal_tol at x_unc (the test of
  /// iterate() on an empty W).
  bool unconstrained_feasible(const QpSettings& settings) const {
    for (int i = 0; i < C; ++i) {
      const double v = v_unc_[at(i)];
      if (v - hi_[at(i)] > settings.primal_tol || lo_[at(i)] - v > settings.primal_tol) return false;
    }
    return true;
  }

  /// The result when x_unc is feasible: at most kRefinements refinement steps on H x + g = 0.
  void finish_unconstrained(const Problem& qp) {
    x_ = x_unc_.template head<N>();
    const double scale = 1.0 + qp.g.template lpNorm<Eigen::Infinity>();
    hx_.noalias() = qp.H * x_;
    for (int pass = 0; pass < kRefinements; ++pass) {
      resid_.template head<N>() = hx_ + qp.g;
      if (!(resid_.template head<N>().template lpNorm<Eigen::Infinity>() > kRefineThreshold * scale)) break;
      cholesky_.solve(resid_.data());
      x_ -= resid_.template head<N>();
      hx_.noalias() = qp.H * x_;
    }
    lambda_bounds_.setZero();
    lambda_rows_.setZero();
    result_set_.clear();
    objective_ = 0.5 * x_.dot(hx_) + qp.g.dot(x_);
    status_ = QpStatus::kOptimal;
  }

  /// Fills the first N columns of every Gram row from the sweep's -H^-1: the bound block is
  /// H^-1, a cumulative row's G(N + r, 0:N) = G(parent) + H^-1(unit) (O(N)), a dense row's
  /// a_r' H^-1 (O(N^2)).
  void build_gram() {
    for (int i = 0; i < N; ++i) {
      double* gi = gram_row(i);
      const double* col = sweep_.negative_inverse_column(i);
      for (int j = 0; j < N; ++j) gi[j] = -col[j];
    }
    if constexpr (M > 0) {
      for (int r = 0; r < M; ++r) {
        double* dst = gram_row(N + r);
        const int unit = rows_.unit(r);
        if (unit >= 0) {
          const int parent = rows_.parent(r);
          const double* hu = gram_row(unit);
          if (parent >= 0) {
            const double* hp = gram_row(N + parent);
            for (int j = 0; j < N; ++j) dst[j] = hp[j] + hu[j];
          } else {
            for (int j = 0; j < N; ++j) dst[j] = hu[j];
          }
        } else {
          const double* a = rows_.row(r);
          for (int j = 0; j < N; ++j) dst[j] = 0.0;
          for (int c = 0; c < N; ++c) {
            if (a[c] != 0.0) detail::axpy(dst, a[c], gram_row(c), N);
          }
        }
      }
    }
  }

  /// Row i of G, completed the first time it is needed in a solve: columns 0..N-1 as
  /// H^-1 abar_i from the Cholesky factor unless the sweep formed them (O(N^2)); then columns
  /// N..N+M-1, G(i, N + s) = G(i, 0:N) a_s (O(M) for cumulative rows, O(N) per dense row).
  const double* full_row(int i) {
    double* gi = gram_row(i);
    const RowState state = row_state_[at(i)];
    if (state == RowState::kFull) return gi;
    row_state_[at(i)] = RowState::kFull;
    if (state == RowState::kEmpty) {
      if (i < N) {
        cholesky_.solve_unit(i, gi);
      } else if constexpr (M > 0) {
        const double* a = rows_.row(i - N);
        for (int j = 0; j < N; ++j) gi[j] = a[j];
        cholesky_.solve(gi);
      }
    }
    if constexpr (M > 0) {
      // Cumulative rows in increasing order (a parent precedes its children), branch-free.
      for (int t = 0; t < rows_.chain_count(); ++t) {
        const int s = rows_.chain_row(t);
        gi[N + s] = gi[rows_.source(s)] + gi[rows_.unit(s)];
      }
      for (int t = 0; t < rows_.dense_count(); ++t) {
        const int s = rows_.dense_row(t);
        gi[N + s] = detail::dot(gi, rows_.row(s), N);
      }
    }
    return gi;
  }

  /// A candidate pivot is usable (the constraint independent of W) above pivot_tol * its Gram
  /// diagonal and when 1 / pivot is finite: a row of tiny norm (1e-155) has a subnormal Gram
  /// diagonal whose reciprocal overflows, which made x NaN under an `optimal` status.
  static bool independent(double pivot, double gpp, const QpSettings& settings) {
    return pivot > settings.pivot_tol * gpp && pivot >= std::numeric_limits<double>::min();
  }

  /// Oriented unconstrained slack of working-set entry q: s_q (Abar x_unc - bound)_q.
  double oriented_slack(int q) const {
    const int i = ws_.index(q);
    const double s = ws_.sign(q);
    return s * (v_unc_[at(i)] - (s > 0.0 ? hi_[at(i)] : lo_[at(i)]));
  }

  /// Adds the warm-start constraints in index order, dropping inconsistent or dependent ones.
  void load_working_set(const QpSettings& settings) {
    for (int i = 0; i < C && ws_.size() < kMaxActive; ++i) {
      const QpActive side = warm_.side[at(i)];
      if (side == QpActive::kInactive) continue;
      const bool equal = lo_[at(i)] == hi_[at(i)];
      double sign = 1.0;
      if (side == QpActive::kLower) {
        if (lo_[at(i)] == -Problem::kInf()) continue;
        sign = -1.0;
      } else if (side == QpActive::kUpper) {
        if (hi_[at(i)] == Problem::kInf()) continue;
      } else if (!equal) {
        continue;
      }
      const double pivot = ws_.candidate(i, sign, full_row(i));
      if (independent(pivot, gram(i, i), settings)) ws_.commit(i, sign, pivot, equal, 0.0);
    }
  }

  /// Constraint values v = Abar x(lambda) for all constraints, O((N + M) k).
  void constraint_values() {
    for (int i = 0; i < C; ++i) v_[at(i)] = v_unc_[at(i)];
    for (int q = 0; q < ws_.size(); ++q) {
      const double coef = -ws_.sign(q) * ws_.lambda(q);
      if (coef != 0.0) detail::axpy(v_.data(), coef, gram_row(ws_.index(q)), C);
    }
  }

  /// The DAQP-form dual active-set loop. Every pass either stops or changes the working set.
  void iterate(const QpSettings& settings) {
    const int cap = cap_of(settings);
    status_ = QpStatus::kIterationLimit;
    double last_dual = -Problem::kInf();
    int stalls = 0;
    // Bound: each pass below increments iterations_ or returns; iterations_ <= cap.
    for (int pass = 0; pass <= cap + 1; ++pass) {
      const int k = ws_.size();
      // 1. Equality-constrained dual optimum lambda* on W: G_WW lambda* = d_W.
      for (int q = 0; q < k; ++q) star_[at(q)] = oriented_slack(q);
      ws_.solve(star_.data());
      // 2. Blocking: the first inequality multiplier to reach zero on the way to lambda*.
      double t = 1.0;
      int block = -1;
      for (int q = 0; q < k; ++q) {
        if (ws_.is_equality(q) || !(star_[at(q)] < -settings.dual_tol)) continue;
        const double lam = ws_.lambda(q) > 0.0 ? ws_.lambda(q) : 0.0;
        const double tq = lam / (lam - star_[at(q)]);
        if (tq < t) {
          t = tq;
          block = q;
        }
      }
      if (block >= 0) {
        if (iterations_ >= cap) return;
        for (int q = 0; q < k; ++q) ws_.lambda(q) += t * (star_[at(q)] - ws_.lambda(q));
        ws_.remove(block);
        ++iterations_;
        continue;
      }
      for (int q = 0; q < k; ++q) ws_.lambda(q) = star_[at(q)];
      // 3. Most violated constraint outside W.
      constraint_values();
      int p = -1;
      double worst = settings.primal_tol;
      double sign = 1.0;
      for (int i = 0; i < C; ++i) {
        if (ws_.position(i) >= 0) continue;
        const double above = v_[at(i)] - hi_[at(i)];
        const double below = lo_[at(i)] - v_[at(i)];
        if (above > worst) {
          worst = above;
          p = i;
          sign = 1.0;
        }
        if (below > worst) {
          worst = below;
          p = i;
          sign = -1.0;
        }
      }
      if (p < 0) {
        status_ = QpStatus::kOptimal;
        return;
      }
      // Cycle guard: the dual objective 1/2 d_W' lambda* must rise between additions.
      double dual = 0.0;
      for (int q = 0; q < k; ++q) dual += oriented_slack(q) * ws_.lambda(q);
      dual *= 0.5;
      const double scale = dual < 0.0 ? -dual : dual;
      if (dual <= last_dual + 1e-15 * (scale > 1.0 ? scale : 1.0)) {
        if (++stalls > settings.cycle_guard) {
          cycle_detected_ = true;
          return;
        }
      } else {
        stalls = 0;
      }
      last_dual = dual > last_dual ? dual : last_dual;
      if (iterations_ >= cap) return;
      if (!add_constraint(p, sign, settings)) return;
    }
  }

  /// Adds violated constraint p (orientation sign). When p depends linearly on W, moves the
  /// multipliers along the dual ray and drops the blocking entry first (repeatedly).
  /// Returns false when the solve must stop (infeasible, or the cap was reached).
  bool add_constraint(int p, double sign, const QpSettings& settings) {
    const bool equal = lo_[at(p)] == hi_[at(p)];
    double lambda_p = 0.0;
    const double* gp = full_row(p);
    const double gpp = gp[p];
    // Bound: each round removes one entry of W (|W| <= N), so N + 1 rounds suffice.
    for (int round = 0; round <= kMaxActive + 1; ++round) {
      const double pivot = ws_.candidate(p, sign, gp);
      const int k = ws_.size();
      if (k < kMaxActive && independent(pivot, gpp, settings)) {
        ws_.commit(p, sign, pivot, equal, lambda_p);
        ++iterations_;
        return true;
      }
      // Dependent: ray d_lambda = (-G_WW^-1 G_Wp, +1) leaves x unchanged and raises the dual.
      double* r = ray_.data();
      const double* l = ws_.candidate_row();
      for (int q = 0; q < k; ++q) r[q] = l[q];
      ws_.back(r);
      double rmax = 1.0;
      for (int q = 0; q < k; ++q) rmax = std::fabs(r[q]) > rmax ? std::fabs(r[q]) : rmax;
      double t = Problem::kInf();
      int block = -1;
      for (int q = 0; q < k; ++q) {
        // d_lambda_q = -r_q; blocks when negative, i.e. r_q > 0.
        if (ws_.is_equality(q) || !(r[q] > 1e-12 * rmax)) continue;
        const double lam = ws_.lambda(q) > 0.0 ? ws_.lambda(q) : 0.0;
        const double tq = lam / r[q];
        if (tq < t) {
          t = tq;
          block = q;
        }
      }
      if (block < 0) {
        status_ = QpStatus::kInfeasible;
        return false;
      }
      if (iterations_ >= cap_of(settings)) return false;
      for (int q = 0; q < k; ++q) ws_.lambda(q) -= t * r[q];
      lambda_p += t;
      ws_.remove(block);
      ++iterations_;
      if (iterations_ >= cap_of(settings)) return false;
    }
    return false;
  }

  static int cap_of(const QpSettings& settings) {
    return settings.max_iterations < 0 ? 0
           : (settings.max_iterations > kIterationHardCap ? kIterationHardCap : settings.max_iterations);
  }

  /// rhs_ = g + Abar_W' s lambda_W, O(N + |W| N).
  void stationarity_rhs(const Problem& qp) {
    rhs_.template head<N>() = qp.g;
    for (int q = 0; q < ws_.size(); ++q) {
      const int i = ws_.index(q);
      const double lam = ws_.sign(q) * ws_.lambda(q);
      if (i < N) {
        rhs_(i) += lam;
      } else if constexpr (M > 0) {
        const double* a = rows_.row(i - N);
        for (int j = 0; j < N; ++j) rhs_(j) += lam * a[j];
      }
    }
  }

  /// x = -H^-1 (g + Abar_W' lambda_W) into x_, then at most kRefinements steps of iterative
  /// refinement x -= H^-1 (H x + g + Abar_W' lambda_W) (restores backward stability when H is
  /// ill-conditioned). Leaves H x in hx_. O(N^2 + |W| N).
  template <class HInverse>
  void primal_from_multipliers(const Problem& qp, const HInverse& h_inv) {
    stationarity_rhs(qp);
    h_inv.negative_solve(rhs_, xp_);
    x_ = xp_.template head<N>();
    const double scale = 1.0 + rhs_.template lpNorm<Eigen::Infinity>();
    hx_.noalias() = qp.H * x_;
    for (int pass = 0; pass < kRefinements; ++pass) {
      resid_.template head<N>() = hx_ + rhs_.template head<N>();
      if (!(resid_.template lpNorm<Eigen::Infinity>() > kRefineThreshold * scale)) return;
      h_inv.negative_solve(resid_, xp_);
      x_ += xp_.template head<N>();
      hx_.noalias() = qp.H * x_;
    }
  }

  /// Oriented residual of working-set entry q at x_: s_q (abar_i' x - bound), O(1) or O(N).
  double active_residual(int q) const {
    const int i = ws_.index(q);
    const double s = ws_.sign(q);
    double v = 0.0;
    if (i < N) {
      v = x_(i);
    } else if constexpr (M > 0) {
      const double* a = rows_.row(i - N);
      for (int j = 0; j < N; ++j) v += a[j] * x_(j);
    }
    return s * (v - (s > 0.0 ? hi_[at(i)] : lo_[at(i)]));
  }

  /// x -= H^-1 Abar_W' s delta for the multiplier correction delta in star_, and H x. Moves x onto
  /// the active constraints without forming g + Abar_W' lambda again, whose rounding (eps |g|,
  /// times |H^-1|) a correction of that sum could not get below: 1.4e-6 on a bound of an MPC QP
  /// with |g| = 5.5e11 (docs/qp.md).
  template <class HInverse>
  void correct_primal(const Problem& qp, const HInverse& h_inv) {
    resid_.template head<N>().setZero();
    for (int q = 0; q < ws_.size(); ++q) {
      const int i = ws_.index(q);
      const double d = ws_.sign(q) * star_[at(q)];
      if (i < N) {
        resid_(i) += d;
      } else if constexpr (M > 0) {
        const double* a = rows_.row(i - N);
        for (int j = 0; j < N; ++j) resid_(j) += d * a[j];
      }
    }
    h_inv.negative_solve(resid_, xp_);
    x_ += xp_.template head<N>();
    hx_.noalias() = qp.H * x_;
  }

  /// x_, then at most kRefinements corrections G_WW delta = residual_W of the multipliers and of x
  /// (iterative refinement against the rounding of H^-1 when H is ill-conditioned), then the
  /// multipliers, working set and objective.
  template <class HInverse>
  void finish(const Problem& qp, const HInverse& h_inv) {
    primal_from_multipliers(qp, h_inv);
    for (int pass = 0; pass < kRefinements; ++pass) {
      double worst = 0.0;
      for (int q = 0; q < ws_.size(); ++q) {
        const double r = active_residual(q);
        star_[at(q)] = r;
        const int i = ws_.index(q);
        const double bound = std::fabs(ws_.sign(q) > 0.0 ? hi_[at(i)] : lo_[at(i)]);
        const double rel = std::fabs(r) / (1.0 + bound);
        worst = rel > worst ? rel : worst;
      }
      if (!(worst > kRefineThreshold)) break;
      ws_.solve(star_.data());
      for (int q = 0; q < ws_.size(); ++q) ws_.lambda(q) += star_[at(q)];
      correct_primal(qp, h_inv);
    }
    lambda_bounds_.setZero();
    lambda_rows_.setZero();
    result_set_.clear();
    for (int q = 0; q < ws_.size(); ++q) {
      const int i = ws_.index(q);
      const double lam = ws_.sign(q) * ws_.lambda(q);
      if (i < N) {
        lambda_bounds_(i) = lam;
      } else if constexpr (M > 0) {
        lambda_rows_(i - N) = lam;
      }
      result_set_.side[at(i)] =
          ws_.is_equality(q) ? QpActive::kEquality : (ws_.sign(q) > 0.0 ? QpActive::kUpper : QpActive::kLower);
    }
    objective_ = 0.5 * x_.dot(hx_) + qp.g.dot(x_);
  }

  static constexpr int kRefinements = 2;             ///< cap on refinement passes in finish()
  static constexpr int kReanchors = 2;               ///< cap on re-anchored continuations in dual_solve()
  static constexpr double kRefineThreshold = 1e-13;  ///< relative residual that triggers a refinement

  // ---- parts (hessian_factor.hpp, row_structure.hpp, working_set_factor.hpp) ----
  CholeskyFactor<N> cholesky_;           ///< H = L L' (shortcut and Gram rows from the factor)
  SweptInverse<N> sweep_;                ///< -H^-1 (Gram rows from the sweep)
  RowStructure<N, M> rows_;              ///< cumulative-row structure of A, cached while A is unchanged
  WorkingSetFactor<N, C> ws_;            ///< W, its orientations, multipliers and the factor of G_WW
  // ---- per solve (padded vectors: only their first N entries are ever written, the rest stay 0) ----
  VectorP rhs_ = VectorP::Zero();        ///< g + Abar_W' lambda (padded), P
  VectorP xp_ = VectorP::Zero();         ///< -H^-1 (g + Abar_W' lambda) (padded), P
  VectorP resid_ = VectorP::Zero();      ///< stationarity residual (padded), P
  VectorP x_unc_ = VectorP::Zero();      ///< unconstrained minimizer -H^-1 g (padded), P
  VectorN hx_ = VectorN::Zero();         ///< H x at the returned x, N
  std::array<double, kC * kG> gram_{};   ///< G = Abar H^-1 Abar', (N + M) x (N + M + 1) row-major, symmetric;
                                         ///< columns 0..N-1 per solve, N..N+M-1 per row on demand,
                                         ///< column N + M always 0 (parent of root rows)
  std::array<RowState, kC> row_state_{};  ///< how much of row i of gram_ this solve formed, N + M
  std::array<double, kC> lo_{};          ///< lower bounds [lb; lbA], N + M
  std::array<double, kC> hi_{};          ///< upper bounds [ub; ubA], N + M
  std::array<double, kC> v_unc_{};       ///< Abar x_unc, N + M
  std::array<double, kC> v_{};           ///< Abar x(lambda) from the Gram matrix, N + M
  std::array<double, kC> v_x_{};         ///< Abar x at the returned x, from x itself, N + M
  std::array<double, kN> star_{};        ///< lambda* of the equality-constrained dual, |W|
  std::array<double, kN> ray_{};         ///< dual ray for a dependent addition, |W|
  WorkingSet warm_{};                    ///< warm-start request of the current solve
  // ---- results ----
  QpStatus status_ = QpStatus::kInvalid;      ///< status of the last solve
  VectorN x_ = VectorN::Zero();              ///< solution, N
  VectorN lambda_bounds_ = VectorN::Zero();  ///< bound multipliers, N
  VectorM lambda_rows_ = VectorM::Zero();    ///< row multipliers, M
  WorkingSet result_set_{};                  ///< final working set
  int iterations_ = 0;                       ///< working-set changes of the last solve
  double objective_ = 0.0;                   ///< objective at x_
  bool cycle_detected_ = false;              ///< iteration_limit came from the cycle guard
  bool swept_ = false;                       ///< the last solve swept H (inverted_hessian())
};

// Out of the class body, so that a translation unit that sees an `extern template` below does
// not compile the solver again (control/instances/ does, once).
template <int N, int M>
QpStatus QpSolver<N, M>::solve(const Problem& qp, const QpSettings& settings) {
  warm_.clear();
  return solve_impl(qp, settings, false);
}

template <int N, int M>
QpStatus QpSolver<N, M>::solve(const Problem& qp, const WorkingSet& warm, const QpSettings& settings) {
  warm_ = warm;
  return solve_impl(qp, settings, true);
}

// The sizes the product runs, compiled once in control/instances/: the MPC's QPs
// (3 Nc variables and rows: Nc = 7 in the article's variant, 20 in ours) and usv-qp's shapes
// for the shared sequences (21 x 35) and for any other file (padded to 60 x 120).
extern template class QpSolver<21, 21>;
extern template class QpSolver<21, 35>;
extern template class QpSolver<60, 60>;
extern template class QpSolver<60, 120>;

}  // namespace usv::qp
