#pragma once
/// Dense dual active-set QP solver (Goldfarb-Idnani family, in the form of DAQP).
///
/// One `QpSolver<N, M>` object is the whole workspace: factors, Gram matrix, working set
/// and results live in fixed-size member arrays; `solve` never allocates, never throws and
/// every loop has a compile-time or settings-given bound. See docs/qp.md for the method.
///
/// Method in brief. With the constraint normals stacked as Abar = [I; A] ((N + M) x N), the
/// solver factors H = L L' once per solve (Cholesky, whose pivots are the LDL' pivots and so
/// double as the convexity test), forms rows of the Gram matrix G = Abar H^-1 Abar'
/// ((N + M) x (N + M)) as needed, and then works entirely in
/// constraint space: for a working set W with
/// orientations s (+1 upper, -1 lower) it keeps G_WW = L_W D_W L_W' (unit lower L_W,
/// diagonal D_W) and updates that factor in O(|W|^2) per added or removed constraint.
/// Rows of A that are cumulative sums (row = earlier row + unit vector, as in the condensed
/// MPC) are detected once per distinct A and give G in O((N + M)^2) instead of O(M N^2).
///
/// Gram rows: from N = 40 up (kRowsFromFactor), a solve that starts with at most kLazyGramLimit
/// working-set entries computes each row it touches from the factor, H^-1 abar_i by two
/// triangular solves (O(N^2) a row), so a solve with few active-set changes never forms H^-1
/// (N^3 / 2). A larger warm start, and every solve below N = 40, inverts H up front by the
/// symmetric sweep (Gauss-Jordan on the SPD matrix) and takes every row from it.
///
/// Shortcut: when the unconstrained minimizer -H^-1 g satisfies every bound and row of a warm
/// solve with an empty working set, it is the solution of the strictly convex QP (zero
/// multipliers) and no Gram row is formed: the common step of a tracking MPC.
#include "qp/qp_types.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

namespace usv::qp {

namespace detail {

/// Two doubles as one SIMD value (GCC/Clang vector extension; SSE2 on x86-64, NEON on AArch64,
/// plain scalar code elsewhere).
typedef double Double2 __attribute__((vector_size(16)));

/// Unaligned load of p[0], p[1].
inline Double2 load2(const double* p) {
  Double2 v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}

/// Unaligned store of v to p[0], p[1].
inline void store2(double* p, Double2 v) { std::memcpy(p, &v, sizeof(v)); }

/// Sum a[i] b[i] for i < n: two-lane partial sums, no reassociation flags needed.
inline double dot(const double* __restrict a, const double* __restrict b, int n) {
  Double2 s0 = {0.0, 0.0};
  Double2 s1 = {0.0, 0.0};
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += load2(a + i) * load2(b + i);
    s1 += load2(a + i + 2) * load2(b + i + 2);
  }
  if (i + 2 <= n) {
    s0 += load2(a + i) * load2(b + i);
    i += 2;
  }
  s0 += s1;
  double s = s0[0] + s0[1];
  if (i < n) s += a[i] * b[i];
  return s;
}

/// y[i] += alpha x[i] for i < n (the even-length main loop vectorizes at -O2).
inline void axpy(double* __restrict y, double alpha, const double* __restrict x, int n) {
  const int even = n & ~1;
  for (int i = 0; i < even; ++i) y[i] += alpha * x[i];
  if (even != n) y[even] += alpha * x[even];
}

/// y0[i] += a0 x[i] and y1[i] += a1 x[i] for i < n: one load of x for two columns.
inline void axpy2(double* __restrict y0, double a0, double* __restrict y1, double a1, const double* __restrict x,
                  int n) {
  const Double2 v0 = {a0, a0};
  const Double2 v1 = {a1, a1};
  int i = 0;
  for (; i + 2 <= n; i += 2) {
    const Double2 xi = load2(x + i);
    store2(y0 + i, load2(y0 + i) + v0 * xi);
    store2(y1 + i, load2(y1 + i) + v1 * xi);
  }
  if (i < n) {
    y0[i] += a0 * x[i];
    y1[i] += a1 * x[i];
  }
}

/// y0[i] += a0 xa[i] + b0 xb[i] and y1[i] += a1 xa[i] + b1 xb[i] for i < n: two columns
/// updated by two vectors with one load and one store of each column per element pair.
inline void axpy2x2(double* __restrict y0, double* __restrict y1, const double* __restrict xa, double a0, double a1,
                    const double* __restrict xb, double b0, double b1, int n) {
  const Double2 va0 = {a0, a0};
  const Double2 va1 = {a1, a1};
  const Double2 vb0 = {b0, b0};
  const Double2 vb1 = {b1, b1};
  int i = 0;
  for (; i + 2 <= n; i += 2) {
    const Double2 pa = load2(xa + i);
    const Double2 pb = load2(xb + i);
    store2(y0 + i, load2(y0 + i) + (va0 * pa + vb0 * pb));
    store2(y1 + i, load2(y1 + i) + (va1 * pa + vb1 * pb));
  }
  if (i < n) {
    y0[i] += a0 * xa[i] + b0 * xb[i];
    y1[i] += a1 * xa[i] + b1 * xb[i];
  }
}

/// True when every p[i], i < n, is finite: 0 x is (+-)0 for finite x and NaN otherwise.
inline bool all_finite(const double* p, int n) {
  Double2 s0 = {0.0, 0.0};
  Double2 s1 = {0.0, 0.0};
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += load2(p + i) * 0.0;
    s1 += load2(p + i + 2) * 0.0;
  }
  s0 += s1;
  double s = s0[0] + s0[1];
  for (; i < n; ++i) s += p[i] * 0.0;
  return s == 0.0;
}

}  // namespace detail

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
  /// Cost: O(N^3) setup (H^-1 by block sweep), O((N + M) N) Gram columns for structured rows
  /// (O(M N^2 + (N + M) M_dense N) for dense rows), then O((N + M) |W| + |W|^2) per iteration.
  QpStatus solve(const Problem& qp, const QpSettings& settings = QpSettings{}) {
    warm_.clear();
    return solve_impl(qp, settings, false);
  }

  /// Warm solve: starts from `warm` (typically working_set() of the previous solve).
  /// Entries that are inconsistent with `qp` (an infinite active bound, `equality` on a
  /// constraint whose bounds differ) or linearly dependent on earlier entries are dropped.
  /// The result does not depend on `warm` beyond ties; only the iteration count does.
  QpStatus solve(const Problem& qp, const WorkingSet& warm, const QpSettings& settings = QpSettings{}) {
    warm_ = warm;
    return solve_impl(qp, settings, true);
  }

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
  int structured_rows() const { return structured_rows_; }
  /// True when the last solve inverted H by the sweep (N < 40, or a warm start of more than
  /// kLazyGramLimit entries), false when it took Gram rows from the Cholesky factor or stopped
  /// at the unconstrained shortcut.
  bool inverted_hessian() const { return inverted_; }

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
  static constexpr std::size_t kM = static_cast<std::size_t>(M);
  static constexpr std::size_t kC = static_cast<std::size_t>(C);
  static constexpr std::size_t kG = kC + 1;  ///< Gram row stride: column N + M is a constant 0
  static constexpr int kPad = N + (N % 2);  ///< N rounded up to even: aligned SIMD columns in the sweep
  static constexpr std::size_t kP = static_cast<std::size_t>(kPad);

  static std::size_t at(int i) { return static_cast<std::size_t>(i); }
  double& gram(int i, int j) { return gram_[at(i) * kG + at(j)]; }
  double* gram_row(int i) { return &gram_[at(i) * kG]; }
  double* ldl_row(int q) { return &ldl_l_[at(q) * kN]; }
  double* chol_col(int j) { return &chol_[at(j) * kN]; }
  double* chol_row(int i) { return &chol_rows_[at(i) * kN]; }

  QpStatus solve_impl(const Problem& qp, const QpSettings& settings, bool warm) {
    iterations_ = 0;
    cycle_detected_ = false;
    k_ = 0;
    pos_.fill(-1);
    inverted_ = false;
    if (!validate(qp) || !update_structure(qp)) return fail(QpStatus::invalid);
    const bool shortcut = warm && warm_.size() == 0;
    const bool from_factor = kRowsFromFactor && !(warm && warm_.size() > kLazyGramLimit);
    if (shortcut || from_factor) {
      if (!cholesky(qp, settings)) return fail(QpStatus::not_convex);
      unconstrained(qp);
      if (shortcut && unconstrained_feasible(settings)) {
        finish_unconstrained(qp);
        return status_;
      }
    }
    if (!from_factor) {
      if (!factor(qp, settings)) return fail(QpStatus::not_convex);
      build_gram();
      inverted_ = true;
      unconstrained(qp);
    }
    row_ready_.fill(false);
    if (warm) load_working_set(settings);
    iterate(settings);
    finish(qp);
    return status_;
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

  /// Finite H, g, A; no NaN bound; lower <= upper; no bound at the wrong infinity.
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

  /// H = L L' (column-major lower L in chol_: column j holds L(j..N-1, j) contiguously; a
  /// row-major copy in chol_rows_ for the solves). Left-looking, two columns per pass, updated
  /// by two earlier columns at a time: each earlier column is loaded once for both, each updated
  /// column stored once per two, and every update is on contiguous two-lane vectors (no
  /// dot-product reductions). The pivots L(j, j)^2 are the LDL' pivots of H, tested
  /// against convexity_tol * max diag(H) exactly as in factor(). About N^3 / 6 multiply-adds.
  bool cholesky(const Problem& qp, const QpSettings& settings) {
    double max_diag = 0.0;
    for (int i = 0; i < N; ++i) max_diag = qp.H(i, i) > max_diag ? qp.H(i, i) : max_diag;
    if (!(max_diag > 0.0)) return false;
    const double pivot_floor = settings.convexity_tol * max_diag;
    for (int j = 0; j < N; ++j) {
      const double* h = qp.H.data() + at(j) * kN;  // column j of H (its lower part is used)
      double* c = chol_col(j);
      for (int i = j; i < N; ++i) c[i] = h[i];
    }
    for (int j = 0; j < N; j += 2) {
      double* c0 = chol_col(j);
      if (j + 1 < N) {
        double* c1 = chol_col(j + 1);
        int k = 0;
        for (; k + 1 < j; k += 2) {  // two earlier columns at a time: half the stores
          const double* la = chol_col(k);
          const double* lb = chol_col(k + 1);
          c0[j] -= la[j] * la[j] + lb[j] * lb[j];
          detail::axpy2x2(c0 + j + 1, c1 + j + 1, la + j + 1, -la[j], -la[j + 1], lb + j + 1, -lb[j], -lb[j + 1],
                          N - j - 1);
        }
        if (k < j) {
          const double* lk = chol_col(k);
          c0[j] -= lk[j] * lk[j];
          detail::axpy2(c0 + j + 1, -lk[j], c1 + j + 1, -lk[j + 1], lk + j + 1, N - j - 1);
        }
      } else {
        for (int k = 0; k < j; ++k) c0[j] -= chol_col(k)[j] * chol_col(k)[j];
      }
      if (!scale_pivot_column(j, pivot_floor)) return false;
      if (j + 1 < N) {
        double* c1 = chol_col(j + 1);
        detail::axpy(c1 + j + 1, -c0[j + 1], c0 + j + 1, N - j - 1);
        if (!scale_pivot_column(j + 1, pivot_floor)) return false;
      }
    }
    return true;
  }

  /// Column j of L from its updated column: pivot test, L(j, j) = sqrt(pivot), L(i, j) /= L(j, j).
  bool scale_pivot_column(int j, double pivot_floor) {
    double* c = chol_col(j);
    const double pivot = c[j];
    if (!(pivot > pivot_floor)) return false;
    c[j] = std::sqrt(pivot);
    const double inv = 1.0 / c[j];
    chol_inv_diag_[at(j)] = inv;
    for (int i = j + 1; i < N; ++i) c[i] *= inv;
    for (int i = j; i < N; ++i) chol_row(i)[j] = c[i];
    return true;
  }

  /// In place: b <- H^-1 b with the row-major copy of the factor (O(N^2)): L y = b by dot
  /// products with the rows, L' x = y by axpys with them, all from aligned row starts.
  void cholesky_solve(double* b) {
    for (int i = 0; i < N; ++i) b[i] = (b[i] - detail::dot(chol_row(i), b, i)) * chol_inv_diag_[at(i)];
    cholesky_back(b);
  }

  /// In place: b <- L^-T b.
  void cholesky_back(double* b) {
    for (int i = N - 1; i >= 0; --i) {
      b[i] *= chol_inv_diag_[at(i)];
      detail::axpy(b, -b[i], chol_row(i), i);
    }
  }

  /// b <- H^-1 e_i (b is overwritten). The forward solve starts at row i, where L^-1 e_i has
  /// its first nonzero.
  void cholesky_solve_unit(int i, double* b) {
    for (int j = 0; j < i; ++j) b[j] = 0.0;
    b[i] = chol_inv_diag_[at(i)];
    for (int j = i + 1; j < N; ++j) b[j] = -detail::dot(chol_row(j) + i, b + i, j - i) * chol_inv_diag_[at(j)];
    cholesky_back(b);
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
    for (int i = 0; i < N; ++i) x_(i) = x_unc_[at(i)];
    const double scale = 1.0 + qp.g.template lpNorm<Eigen::Infinity>();
    hx_.noalias() = qp.H * x_;
    for (int pass = 0; pass < kRefinements; ++pass) {
      resid_.template head<N>() = hx_ + qp.g;
      if (!(resid_.template head<N>().template lpNorm<Eigen::Infinity>() > kRefineThreshold * scale)) break;
      cholesky_solve(resid_.data());
      x_ -= resid_.template head<N>();
      hx_.noalias() = qp.H * x_;
    }
    k_ = 0;
    lambda_bounds_.setZero();
    lambda_rows_.setZero();
    result_set_.clear();
    objective_ = 0.5 * x_.dot(hx_) + qp.g.dot(x_);
    status_ = QpStatus::optimal;
  }

  /// H^-1 by the symmetric sweep operator on the (even-padded) matrix sweep_, two pivots per
  /// pass (a 2 x 2 block sweep: one read-modify-write of the matrix per pair of pivots). After
  /// sweeping pivots 0..P-1, sweep_ holds -H^-1 (and -1 on the padding diagonal). The pivots
  /// p and s = r - q^2 / p of each 2 x 2 block are the LDL' pivots of H (Schur complements), so
  /// one below convexity_tol * max diag(H) means not (numerically) SPD.
  /// Cost: about N^3 / 2 multiply-add pairs on two-lane vectors. Then copies H^-1 into the
  /// top-left N x N block of the Gram matrix.
  bool factor(const Problem& qp, const QpSettings& settings) {
    double max_diag = 0.0;
    for (int i = 0; i < N; ++i) max_diag = qp.H(i, i) > max_diag ? qp.H(i, i) : max_diag;
    if (!(max_diag > 0.0)) return false;
    const double pivot_floor = settings.convexity_tol * max_diag;
    double* a = sweep_.data();  // column-major P x P
    sweep_.template topLeftCorner<N, N>() = qp.H.template selfadjointView<Eigen::Lower>();
    if constexpr (kPad > N) {
      sweep_.col(N).setZero();
      sweep_.row(N).setZero();
      sweep_(N, N) = 1.0;
    }
    double* c0 = pair_c0_.data();
    double* c1 = pair_c1_.data();
    double* d0 = pair_d0_.data();
    double* d1 = pair_d1_.data();
    for (int k = 0; k < kPad; k += 2) {
      double* ak0 = a + at(k) * kP;
      double* ak1 = a + at(k + 1) * kP;
      const double p = ak0[k];
      const double q = ak0[k + 1];
      const double r = ak1[k + 1];
      if (!(p > pivot_floor)) return false;
      const double q_over_p = q / p;
      const double schur = r - q * q_over_p;
      if (k + 1 < N && !(schur > pivot_floor)) return false;
      // B^-1 for B = [p q; q r], via the Schur complement (same rounding as two single sweeps).
      const double i11 = 1.0 / schur;
      const double i01 = -q_over_p * i11;
      const double i00 = 1.0 / p + q_over_p * q_over_p * i11;
      for (int i = 0; i < kPad; ++i) {
        c0[i] = ak0[i];
        c1[i] = ak1[i];
      }
      c0[k] = 0.0;
      c0[k + 1] = 0.0;
      c1[k] = 0.0;
      c1[k + 1] = 0.0;
      const detail::Double2 v00 = {i00, i00};
      const detail::Double2 v01 = {i01, i01};
      const detail::Double2 v11 = {i11, i11};
      for (int i = 0; i < kPad; i += 2) {
        const detail::Double2 x0 = detail::load2(c0 + i);
        const detail::Double2 x1 = detail::load2(c1 + i);
        detail::store2(d0 + i, x0 * v00 + x1 * v01);
        detail::store2(d1 + i, x0 * v01 + x1 * v11);
      }
      // A -= C B^-1 C' on every row and column outside the pair.
      for (int j = 0; j < kPad; ++j) {
        const detail::Double2 f0 = {c0[j], c0[j]};
        const detail::Double2 f1 = {c1[j], c1[j]};
        double* aj = a + at(j) * kP;
        for (int i = 0; i < kPad; i += 2) {
          detail::store2(aj + i, detail::load2(aj + i) - (detail::load2(d0 + i) * f0 + detail::load2(d1 + i) * f1));
        }
      }
      for (int i = 0; i < kPad; ++i) {
        ak0[i] = d0[i];
        ak1[i] = d1[i];
        a[at(i) * kP + at(k)] = d0[i];
        a[at(i) * kP + at(k + 1)] = d1[i];
      }
      ak0[k] = -i00;
      ak0[k + 1] = -i01;
      ak1[k] = -i01;
      ak1[k + 1] = -i11;
    }
    for (int i = 0; i < N; ++i) {
      double* gi = gram_row(i);
      const double* col = a + at(i) * kP;
      for (int j = 0; j < N; ++j) gi[j] = -col[j];
    }
    return true;
  }

  /// Detects cumulative-sum rows (row r = row parent + e_unit with 0/1 entries, or a single
  /// unit entry) when A differs from the cached copy. O(M N) when A is unchanged. False when A
  /// has a non-finite entry (checked only when A changed: the cached copy was checked).
  bool update_structure(const Problem& qp) {
    if constexpr (M > 0) {
      // Bitwise, so -0.0 against 0.0 counts as a change (libc's vectorized memcmp: 0.2 us at
      // 60 x 60 against 1 us for an element loop).
      // NOLINTNEXTLINE(bugprone-suspicious-memory-comparison,cert-exp42-c,cert-flp37-c): the bits are the test
      if (structure_valid_ && std::memcmp(a_cache_.data(), qp.A.data(), sizeof(double) * kM * kN) == 0) return true;
      structure_valid_ = false;
      if (!detail::all_finite(qp.A.data(), M * N)) return false;
      a_cache_ = qp.A;
      for (int r = 0; r < M; ++r) {
        for (int j = 0; j < N; ++j) a_rows_[at(r) * kN + at(j)] = qp.A(r, j);
      }
      structured_rows_ = 0;
      for (int r = 0; r < M; ++r) {
        const double* row = &a_rows_[at(r) * kN];
        row_parent_[at(r)] = -1;
        row_unit_[at(r)] = -1;
        bool binary = true;
        int nnz = 0;
        int last = -1;
        for (int j = 0; j < N; ++j) {
          binary = binary && (row[j] == 0.0 || row[j] == 1.0);
          if (row[j] != 0.0) {
            ++nnz;
            last = j;
          }
        }
        if (!binary || nnz == 0) continue;  // dense (or zero) row
        if (nnz == 1) {
          row_unit_[at(r)] = last;
          ++structured_rows_;
          continue;
        }
        for (int s = r - 1; s >= 0; --s) {
          if (row_unit_[at(s)] < 0) continue;
          const double* other = &a_rows_[at(s) * kN];
          bool match = other[last] == 0.0;
          for (int j = 0; j < N && match; ++j) match = (j == last) || (other[j] == row[j]);
          if (match) {
            row_parent_[at(r)] = s;
            row_unit_[at(r)] = last;
            ++structured_rows_;
            break;
          }
        }
      }
      chain_count_ = 0;
      dense_count_ = 0;
      for (int r = 0; r < M; ++r) {
        if (row_unit_[at(r)] >= 0) {
          chain_rows_[at(chain_count_++)] = r;
          row_source_[at(r)] = row_parent_[at(r)] >= 0 ? N + row_parent_[at(r)] : C;  // C: the zero column
        } else {
          dense_rows_[at(dense_count_++)] = r;
        }
      }
      structure_valid_ = true;
    }
    return true;
  }

  /// Fills the first N columns of G = Abar H^-1 Abar' for the rows from the sweep's H^-1:
  /// G(N + r, 0:N) = a_r' H^-1 (O(N) per cumulative row, O(N^2) per dense row). The top-left
  /// block is already H^-1.
  void build_gram() {
    if constexpr (M > 0) {
      for (int r = 0; r < M; ++r) {
        double* dst = gram_row(N + r);
        const int unit = row_unit_[at(r)];
        if (unit >= 0) {
          const int parent = row_parent_[at(r)];
          const double* hu = gram_row(unit);
          if (parent >= 0) {
            const double* hp = gram_row(N + parent);
            for (int j = 0; j < N; ++j) dst[j] = hp[j] + hu[j];
          } else {
            for (int j = 0; j < N; ++j) dst[j] = hu[j];
          }
        } else {
          const double* a = &a_rows_[at(r) * kN];
          for (int j = 0; j < N; ++j) dst[j] = 0.0;
          for (int c = 0; c < N; ++c) {
            if (a[c] != 0.0) detail::axpy(dst, a[c], gram_row(c), N);
          }
        }
      }
    }
  }

  /// Completes row i of G the first time it is needed in a solve: without the sweep, columns
  /// 0..N-1 as H^-1 abar_i from the Cholesky factor (O(N^2)); then columns N..N+M-1,
  /// G(i, N + s) = G(i, 0:N) a_s (O(M) for cumulative rows, O(N) per dense row).
  const double* full_row(int i) {
    double* gi = gram_row(i);
    if (row_ready_[at(i)]) return gi;
    row_ready_[at(i)] = true;
    if (!inverted_) {
      if (i < N) {
        cholesky_solve_unit(i, gi);
      } else if constexpr (M > 0) {
        const double* a = &a_rows_[at(i - N) * kN];
        for (int j = 0; j < N; ++j) gi[j] = a[j];
        cholesky_solve(gi);
      }
    }
    if constexpr (M > 0) {
      // Cumulative rows in increasing order (a parent precedes its children), branch-free.
      for (int t = 0; t < chain_count_; ++t) {
        const int s = chain_rows_[at(t)];
        gi[N + s] = gi[row_source_[at(s)]] + gi[row_unit_[at(s)]];
      }
      for (int t = 0; t < dense_count_; ++t) {
        const int s = dense_rows_[at(t)];
        gi[N + s] = detail::dot(gi, &a_rows_[at(s) * kN], N);
      }
    }
    return gi;
  }

  /// x_unc = -H^-1 g (by the sweep's inverse when there is one, else by the Cholesky factor)
  /// and the constraint values Abar x_unc.
  void unconstrained(const Problem& qp) {
    if (inverted_) {
      rhs_.setZero();
      rhs_.template head<N>() = qp.g;
      xp_.noalias() = sweep_ * rhs_;  // -H^-1 g (padding entries stay 0)
      for (int i = 0; i < N; ++i) x_unc_[at(i)] = xp_(i);
    } else {
      for (int i = 0; i < N; ++i) x_unc_[at(i)] = -qp.g(i);
      cholesky_solve(x_unc_.data());
    }
    for (int i = 0; i < N; ++i) v_unc_[at(i)] = x_unc_[at(i)];
    for (int r = 0; r < M; ++r) {
      const int unit = row_unit_[at(r)];
      if (unit >= 0) {
        const int parent = row_parent_[at(r)];
        v_unc_[at(N + r)] = (parent >= 0 ? v_unc_[at(N + parent)] : 0.0) + x_unc_[at(unit)];
      } else {
        v_unc_[at(N + r)] = detail::dot(&a_rows_[at(r) * kN], x_unc_.data(), N);
      }
    }
  }

  /// Candidate row of the L D L' factor for constraint p with orientation sign (+1 / -1):
  /// writes l into ldl_row(k_) and returns the pivot G_pp - l' D l (O(k^2)).
  double ldl_candidate(int p, double sign) {
    double* y = ldl_row(k_);
    const double* gp = full_row(p);
    for (int q = 0; q < k_; ++q) y[q] = sign * w_sign_[at(q)] * gp[w_idx_[at(q)]];
    double pivot = gp[p];
    for (int q = 0; q < k_; ++q) {
      const double yq = y[q] - detail::dot(ldl_row(q), y, q);
      y[q] = yq;
    }
    for (int q = 0; q < k_; ++q) {
      const double lq = y[q] * ldl_dinv_[at(q)];
      pivot -= lq * y[q];
      y[q] = lq;
    }
    return pivot;
  }

  /// A candidate pivot is usable (the constraint independent of W) above pivot_tol * its Gram
  /// diagonal and when 1 / pivot is finite: a row of tiny norm (1e-155) has a subnormal Gram
  /// diagonal whose reciprocal overflows, which made x NaN under an `optimal` status.
  static bool independent(double pivot, double gpp, const QpSettings& settings) {
    return pivot > settings.pivot_tol * gpp && pivot >= std::numeric_limits<double>::min();
  }

  /// Appends the candidate row written by ldl_candidate as working-set entry k_.
  void ldl_commit(int p, double sign, double pivot, bool free_multiplier, double lambda) {
    w_idx_[at(k_)] = p;
    w_sign_[at(k_)] = sign;
    w_free_[at(k_)] = free_multiplier;
    ldl_d_[at(k_)] = pivot;
    ldl_dinv_[at(k_)] = 1.0 / pivot;
    lambda_[at(k_)] = lambda;
    pos_[at(p)] = k_;
    ++k_;
  }

  /// Removes working-set entry q; rank-one update of the trailing factor (O(k^2)).
  void ldl_remove(int q) {
    const int tail = k_ - 1 - q;
    for (int i = 0; i < tail; ++i) tmp_[at(i)] = ldl_row(q + 1 + i)[q];
    double alpha = ldl_d_[at(q)];
    pos_[at(w_idx_[at(q)])] = -1;
    for (int i = q + 1; i < k_; ++i) {
      double* src = ldl_row(i);
      double* dst = ldl_row(i - 1);
      for (int j = 0; j < q; ++j) dst[j] = src[j];
      for (int j = q + 1; j < i; ++j) dst[j - 1] = src[j];
      ldl_d_[at(i - 1)] = ldl_d_[at(i)];
      ldl_dinv_[at(i - 1)] = ldl_dinv_[at(i)];
      w_idx_[at(i - 1)] = w_idx_[at(i)];
      w_sign_[at(i - 1)] = w_sign_[at(i)];
      w_free_[at(i - 1)] = w_free_[at(i)];
      lambda_[at(i - 1)] = lambda_[at(i)];
      pos_[at(w_idx_[at(i - 1)])] = i - 1;
    }
    --k_;
    // L22 D2 L22' + alpha w w' (Gill, Golub, Murray & Saunders 1974, method C1).
    for (int j = 0; j < tail; ++j) {
      const int jj = q + j;
      const double p = tmp_[at(j)];
      const double d_old = ldl_d_[at(jj)];
      const double d_new = d_old + alpha * p * p;
      const double inv_new = 1.0 / d_new;
      const double beta = p * alpha * inv_new;
      alpha = d_old * alpha * inv_new;
      ldl_d_[at(jj)] = d_new;
      ldl_dinv_[at(jj)] = inv_new;
      for (int i = j + 1; i < tail; ++i) {
        double& lij = ldl_row(q + i)[jj];
        tmp_[at(i)] -= p * lij;
        lij += beta * tmp_[at(i)];
      }
    }
  }

  /// In place: b <- L^-T b over the first k_ entries (unit upper solve).
  void ldl_back(double* b) {
    for (int q = k_ - 1; q > 0; --q) detail::axpy(b, -b[q], ldl_row(q), q);
  }

  /// In place: b <- (L D L')^-1 b over the first k_ entries.
  void ldl_solve(double* b) {
    for (int q = 1; q < k_; ++q) b[q] -= detail::dot(ldl_row(q), b, q);
    for (int q = 0; q < k_; ++q) b[q] *= ldl_dinv_[at(q)];
    ldl_back(b);
  }

  /// Oriented unconstrained slack of working-set entry q: s_q (Abar x_unc - bound)_q.
  double oriented_slack(int q) const {
    const int i = w_idx_[at(q)];
    const double s = w_sign_[at(q)];
    return s * (v_unc_[at(i)] - (s > 0.0 ? hi_[at(i)] : lo_[at(i)]));
  }

  /// Adds the warm-start constraints in index order, dropping inconsistent or dependent ones.
  void load_working_set(const QpSettings& settings) {
    for (int i = 0; i < C && k_ < kMaxActive; ++i) {
      const QpActive side = warm_.side[at(i)];
      if (side == QpActive::inactive) continue;
      const bool equal = lo_[at(i)] == hi_[at(i)];
      double sign = 1.0;
      if (side == QpActive::lower) {
        if (lo_[at(i)] == -Problem::kInf()) continue;
        sign = -1.0;
      } else if (side == QpActive::upper) {
        if (hi_[at(i)] == Problem::kInf()) continue;
      } else if (!equal) {
        continue;
      }
      const double pivot = ldl_candidate(i, sign);
      if (independent(pivot, gram(i, i), settings)) ldl_commit(i, sign, pivot, equal, 0.0);
    }
  }

  /// Constraint values v = Abar x(lambda) for all constraints, O((N + M) k).
  void constraint_values() {
    for (int i = 0; i < C; ++i) v_[at(i)] = v_unc_[at(i)];
    for (int q = 0; q < k_; ++q) {
      const double coef = -w_sign_[at(q)] * lambda_[at(q)];
      if (coef != 0.0) detail::axpy(v_.data(), coef, gram_row(w_idx_[at(q)]), C);
    }
  }

  /// The DAQP-form dual active-set loop. Every pass either stops or changes the working set.
  void iterate(const QpSettings& settings) {
    const int cap = cap_of(settings);
    status_ = QpStatus::iteration_limit;
    double last_dual = -Problem::kInf();
    int stalls = 0;
    // Bound: each pass below increments iterations_ or returns; iterations_ <= cap.
    for (int pass = 0; pass <= cap + 1; ++pass) {
      // 1. Equality-constrained dual optimum lambda* on W: G_WW lambda* = d_W.
      for (int q = 0; q < k_; ++q) star_[at(q)] = oriented_slack(q);
      ldl_solve(star_.data());
      // 2. Blocking: the first inequality multiplier to reach zero on the way to lambda*.
      double t = 1.0;
      int block = -1;
      for (int q = 0; q < k_; ++q) {
        if (w_free_[at(q)] || !(star_[at(q)] < -settings.dual_tol)) continue;
        const double lam = lambda_[at(q)] > 0.0 ? lambda_[at(q)] : 0.0;
        const double tq = lam / (lam - star_[at(q)]);
        if (tq < t) {
          t = tq;
          block = q;
        }
      }
      if (block >= 0) {
        if (iterations_ >= cap) return;
        for (int q = 0; q < k_; ++q) lambda_[at(q)] += t * (star_[at(q)] - lambda_[at(q)]);
        ldl_remove(block);
        ++iterations_;
        continue;
      }
      for (int q = 0; q < k_; ++q) lambda_[at(q)] = star_[at(q)];
      // 3. Most violated constraint outside W.
      constraint_values();
      int p = -1;
      double worst = settings.primal_tol;
      double sign = 1.0;
      for (int i = 0; i < C; ++i) {
        if (pos_[at(i)] >= 0) continue;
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
        status_ = QpStatus::optimal;
        return;
      }
      // Cycle guard: the dual objective 1/2 d_W' lambda* must rise between additions.
      double dual = 0.0;
      for (int q = 0; q < k_; ++q) dual += oriented_slack(q) * lambda_[at(q)];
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
    const double gpp = full_row(p)[p];
    // Bound: each round removes one entry of W (k_ <= N), so N + 1 rounds suffice.
    for (int round = 0; round <= kMaxActive + 1; ++round) {
      const double pivot = ldl_candidate(p, sign);
      if (k_ < kMaxActive && independent(pivot, gpp, settings)) {
        ldl_commit(p, sign, pivot, equal, lambda_p);
        ++iterations_;
        return true;
      }
      // Dependent: ray d_lambda = (-G_WW^-1 G_Wp, +1) leaves x unchanged and raises the dual.
      double* r = ray_.data();
      const double* l = ldl_row(k_);
      for (int q = 0; q < k_; ++q) r[q] = l[q];
      ldl_back(r);
      double rmax = 1.0;
      for (int q = 0; q < k_; ++q) rmax = std::fabs(r[q]) > rmax ? std::fabs(r[q]) : rmax;
      double t = Problem::kInf();
      int block = -1;
      for (int q = 0; q < k_; ++q) {
        // d_lambda_q = -r_q; blocks when negative, i.e. r_q > 0.
        if (w_free_[at(q)] || !(r[q] > 1e-12 * rmax)) continue;
        const double lam = lambda_[at(q)] > 0.0 ? lambda_[at(q)] : 0.0;
        const double tq = lam / r[q];
        if (tq < t) {
          t = tq;
          block = q;
        }
      }
      if (block < 0) {
        status_ = QpStatus::infeasible;
        return false;
      }
      if (iterations_ >= cap_of(settings)) return false;
      for (int q = 0; q < k_; ++q) lambda_[at(q)] -= t * r[q];
      lambda_p += t;
      ldl_remove(block);
      ++iterations_;
      if (iterations_ >= cap_of(settings)) return false;
    }
    return false;
  }

  static int cap_of(const QpSettings& settings) {
    return settings.max_iterations < 0 ? 0
           : (settings.max_iterations > kIterationHardCap ? kIterationHardCap : settings.max_iterations);
  }

  /// x = -H^-1 (g + Abar_W' lambda_W) into x_, then at most kRefinements steps of iterative
  /// refinement x -= H^-1 (H x + g + Abar_W' lambda_W) (restores backward stability when H is
  /// ill-conditioned). Leaves H x in hx_. O(N^2 + |W| N).
  void primal_from_multipliers(const Problem& qp) {
    rhs_.setZero();
    rhs_.template head<N>() = qp.g;
    for (int q = 0; q < k_; ++q) {
      const int i = w_idx_[at(q)];
      const double lam = w_sign_[at(q)] * lambda_[at(q)];
      if (i < N) {
        rhs_(i) += lam;
      } else if constexpr (M > 0) {
        const double* a = &a_rows_[at(i - N) * kN];
        for (int j = 0; j < N; ++j) rhs_(j) += lam * a[j];
      }
    }
    if (inverted_) {
      xp_.noalias() = sweep_ * rhs_;
    } else {
      xp_ = -rhs_;
      cholesky_solve(xp_.data());
    }
    x_ = xp_.template head<N>();
    const double scale = 1.0 + rhs_.template lpNorm<Eigen::Infinity>();
    hx_.noalias() = qp.H * x_;
    for (int pass = 0; pass < kRefinements; ++pass) {
      resid_.setZero();
      resid_.template head<N>() = hx_ + rhs_.template head<N>();
      if (!(resid_.template lpNorm<Eigen::Infinity>() > kRefineThreshold * scale)) return;
      if (inverted_) {
        xp_.noalias() = sweep_ * resid_;
        x_ += xp_.template head<N>();
      } else {
        cholesky_solve(resid_.data());
        x_ -= resid_.template head<N>();
      }
      hx_.noalias() = qp.H * x_;
    }
  }

  /// Oriented residual of working-set entry q at x_: s_q (abar_i' x - bound), O(1) or O(N).
  double active_residual(int q) const {
    const int i = w_idx_[at(q)];
    const double s = w_sign_[at(q)];
    double v = 0.0;
    if (i < N) {
      v = x_(i);
    } else if constexpr (M > 0) {
      const double* a = &a_rows_[at(i - N) * kN];
      for (int j = 0; j < N; ++j) v += a[j] * x_(j);
    }
    return s * (v - (s > 0.0 ? hi_[at(i)] : lo_[at(i)]));
  }

  /// x_, then at most kRefinements corrections G_WW delta = residual_W of the multipliers
  /// (iterative refinement against the rounding of H^-1 when H is ill-conditioned), then the
  /// multipliers, working set and objective.
  void finish(const Problem& qp) {
    primal_from_multipliers(qp);
    for (int pass = 0; pass < kRefinements; ++pass) {
      double worst = 0.0;
      for (int q = 0; q < k_; ++q) {
        const double r = active_residual(q);
        star_[at(q)] = r;
        const int i = w_idx_[at(q)];
        const double bound = std::fabs(w_sign_[at(q)] > 0.0 ? hi_[at(i)] : lo_[at(i)]);
        const double rel = std::fabs(r) / (1.0 + bound);
        worst = rel > worst ? rel : worst;
      }
      if (!(worst > kRefineThreshold)) break;
      ldl_solve(star_.data());
      for (int q = 0; q < k_; ++q) lambda_[at(q)] += star_[at(q)];
      primal_from_multipliers(qp);
    }
    lambda_bounds_.setZero();
    lambda_rows_.setZero();
    result_set_.clear();
    for (int q = 0; q < k_; ++q) {
      const int i = w_idx_[at(q)];
      const double lam = w_sign_[at(q)] * lambda_[at(q)];
      if (i < N) {
        lambda_bounds_(i) = lam;
      } else if constexpr (M > 0) {
        lambda_rows_(i - N) = lam;
      }
      result_set_.side[at(i)] =
          w_free_[at(q)] ? QpActive::equality : (w_sign_[at(q)] > 0.0 ? QpActive::upper : QpActive::lower);
    }
    objective_ = 0.5 * x_.dot(hx_) + qp.g.dot(x_);
  }

  static constexpr int kRefinements = 2;            ///< cap on refinement passes in finish()
  static constexpr double kRefineThreshold = 1e-13;  ///< relative residual that triggers a refinement

  // ---- factors of H (per solve) ----
  std::array<double, kN * kN> chol_{};       ///< Cholesky factor L of H, column-major lower, N x N (factoring)
  alignas(16) std::array<double, kN * kN> chol_rows_{};  ///< the same L row-major, N x N (solves)
  std::array<double, kN> chol_inv_diag_{};   ///< 1 / L(i, i), N
  using MatrixP = Eigen::Matrix<double, kPad, kPad>;
  using VectorP = Eigen::Matrix<double, kPad, 1>;
  MatrixP sweep_ = MatrixP::Identity();      ///< -H^-1 after factor() (padded with -I), P x P, P = N rounded up to even
  std::array<double, kP> pair_c0_{};        ///< sweep: first pivot column (pair rows zeroed), P
  std::array<double, kP> pair_c1_{};        ///< sweep: second pivot column (pair rows zeroed), P
  std::array<double, kP> pair_d0_{};        ///< sweep: first column of C B^-1, P
  std::array<double, kP> pair_d1_{};        ///< sweep: second column of C B^-1, P
  VectorP rhs_ = VectorP::Zero();            ///< g + Abar_W' lambda (padded), P
  VectorP xp_ = VectorP::Zero();             ///< -H^-1 (g + Abar_W' lambda), by the sweep or the factor (padded), P
  VectorP resid_ = VectorP::Zero();          ///< stationarity residual (padded), P
  VectorN hx_ = VectorN::Zero();             ///< H x at the returned x, N
  std::array<double, kN> x_unc_{};      ///< unconstrained minimizer -H^-1 g, N
  // ---- constraints (per solve) ----
  std::array<double, kC * kG> gram_{};  ///< G = Abar H^-1 Abar', (N + M) x (N + M + 1) row-major, symmetric;
                                        ///< columns 0..N-1 filled per solve, N..N+M-1 per row on demand,
                                        ///< column N + M always 0 (parent of root rows)
  std::array<bool, kC> row_ready_{};    ///< row i of gram_ complete in this solve, N + M
  std::array<double, kC> lo_{};         ///< lower bounds [lb; lbA], N + M
  std::array<double, kC> hi_{};         ///< upper bounds [ub; ubA], N + M
  std::array<double, kC> v_unc_{};      ///< Abar x_unc, N + M
  std::array<double, kC> v_{};          ///< Abar x(lambda), N + M
  // ---- row structure (cached across solves while A is unchanged) ----
  Eigen::Matrix<double, M, N> a_cache_ = Eigen::Matrix<double, M, N>::Zero();  ///< copy of A, M x N (change test)
  std::array<double, kM * kN> a_rows_{};  ///< copy of A, M x N row-major
  std::array<int, kM> row_parent_{};      ///< earlier row that this row extends, or -1
  std::array<int, kM> row_unit_{};        ///< unit column added to the parent, or -1 for a dense row
  std::array<int, kM> row_source_{};      ///< Gram column of the parent (N + parent), or N + M for a root
  std::array<int, kM> chain_rows_{};      ///< cumulative rows in increasing order, chain_count_
  std::array<int, kM> dense_rows_{};      ///< dense rows, dense_count_
  int chain_count_ = 0;                   ///< number of cumulative rows
  int dense_count_ = 0;                   ///< number of dense rows
  bool structure_valid_ = false;          ///< a_rows_ / row_* describe the cached A
  int structured_rows_ = 0;               ///< rows with row_unit_ >= 0
  // ---- working set W and its factor G_WW = L D L' (oriented) ----
  int k_ = 0;                               ///< |W|, 0..N
  std::array<int, kN> w_idx_{};             ///< constraint index of entry q, |W|
  std::array<double, kN> w_sign_{};         ///< orientation +1 upper / -1 lower, |W|
  std::array<bool, kN> w_free_{};           ///< equality constraint (multiplier of either sign), |W|
  std::array<int, kC> pos_{};               ///< entry of constraint i in W, or -1; N + M
  std::array<double, (kN + 1) * kN> ldl_l_{};  ///< unit lower L (row q holds L(q, 0..q-1)), (N + 1) x N
                                            ///< row-major; row |W| holds the candidate row
  std::array<double, kN> ldl_d_{};          ///< D, |W|
  std::array<double, kN> ldl_dinv_{};       ///< 1 / D, |W|
  std::array<double, kN> lambda_{};         ///< oriented multipliers (>= 0 for inequalities), |W|
  std::array<double, kN> star_{};           ///< lambda* of the equality-constrained dual, |W|
  std::array<double, kN> ray_{};            ///< dual ray for a dependent addition, |W|
  std::array<double, kN> tmp_{};            ///< scratch for the factor update, |W|
  WorkingSet warm_{};                       ///< warm-start request of the current solve
  // ---- results ----
  QpStatus status_ = QpStatus::invalid;     ///< status of the last solve
  VectorN x_ = VectorN::Zero();             ///< solution, N
  VectorN lambda_bounds_ = VectorN::Zero(); ///< bound multipliers, N
  VectorM lambda_rows_ = VectorM::Zero();   ///< row multipliers, M
  WorkingSet result_set_{};                 ///< final working set
  int iterations_ = 0;                      ///< working-set changes of the last solve
  double objective_ = 0.0;                  ///< objective at x_
  bool cycle_detected_ = false;             ///< iteration_limit came from the cycle guard
  bool inverted_ = false;                   ///< this solve took its Gram rows from the sweep's H^-1
};

}  // namespace usv::qp
