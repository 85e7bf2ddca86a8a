#pragma once
/// The two representations of H^-1 the QP solver uses (docs/qp.md, steps 2 and 2b), as two
/// types so that neither can be read as the other:
///
/// * CholeskyFactor<N>: H = L L'. Applies H^-1 by two triangular solves, O(N^2) per vector.
/// * SweptInverse<N>: -H^-1 itself, by the symmetric sweep operator (N^3 / 2). Applies it by one
///   matrix-vector product and hands out its columns.
///
/// Both test the same pivots, the LDL' pivots of H, against convexity_tol * max diag(H), and both
/// offer negative_solve(rhs, out): out = -H^-1 rhs on vectors of N rounded up to even (padding
/// entries of rhs zero), so a solver function written against either is the same code.
#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "qp/qp_kernels.hpp"

namespace usv::qp {

/// H = L L' of an N x N symmetric matrix, from its lower triangle. Left-looking, two columns per
/// pass, each updated by two earlier columns at a time on contiguous two-lane vectors (no
/// dot-product reductions): about N^3 / 6 multiply-adds. Kept column-major (factoring) and
/// row-major (solves).
template <int N>
class CholeskyFactor {
 public:
  static constexpr int kPad = N + (N % 2);                ///< N rounded up to even
  using VectorP = Eigen::Matrix<double, kPad, 1>;         ///< padded vector, P
  using MatrixN = Eigen::Matrix<double, N, N>;            ///< N x N

  /// Factors h + diagonal_shift I. False when a pivot L(j, j)^2 is not above convexity_tol *
  /// max diag(h + diagonal_shift I), or when no diagonal entry is positive; the factor is then
  /// incomplete and must not be used.
  bool factor(const MatrixN& h, double convexity_tol, double diagonal_shift = 0.0) {
    double max_diag = 0.0;
    for (int i = 0; i < N; ++i) max_diag = h(i, i) > max_diag ? h(i, i) : max_diag;
    if (!(max_diag > 0.0)) return false;
    const double pivot_floor = convexity_tol * (max_diag + diagonal_shift);
    for (int j = 0; j < N; ++j) {
      const double* hj = h.data() + at(j) * kN;  // column j of h (its lower part is used)
      double* c = col(j);
      for (int i = j; i < N; ++i) c[i] = hj[i];
      if (diagonal_shift != 0.0) c[j] += diagonal_shift;
    }
    for (int j = 0; j < N; j += 2) {
      double* c0 = col(j);
      if (j + 1 < N) {
        double* c1 = col(j + 1);
        int k = 0;
        for (; k + 1 < j; k += 2) {  // two earlier columns at a time: half the stores
          const double* la = col(k);
          const double* lb = col(k + 1);
          c0[j] -= la[j] * la[j] + lb[j] * lb[j];
          detail::axpy2x2(c0 + j + 1, c1 + j + 1, la + j + 1, -la[j], -la[j + 1], lb + j + 1, -lb[j], -lb[j + 1],
                          N - j - 1);
        }
        if (k < j) {
          const double* lk = col(k);
          c0[j] -= lk[j] * lk[j];
          detail::axpy2(c0 + j + 1, -lk[j], c1 + j + 1, -lk[j + 1], lk + j + 1, N - j - 1);
        }
      } else {
        for (int k = 0; k < j; ++k) c0[j] -= col(k)[j] * col(k)[j];
      }
      if (!scale_pivot_column(j, pivot_floor)) return false;
      if (j + 1 < N) {
        double* c1 = col(j + 1);
        detail::axpy(c1 + j + 1, -c0[j + 1], c0 + j + 1, N - j - 1);
        if (!scale_pivot_column(j + 1, pivot_floor)) return false;
      }
    }
    return true;
  }

  /// In place: b <- H^-1 b (N entries), O(N^2): L y = b by dot products with the rows,
  /// L' x = y by axpys with them, all from aligned row starts.
  void solve(double* b) const {
    for (int i = 0; i < N; ++i) b[i] = (b[i] - detail::dot(row(i), b, i)) * inv_diag_[at(i)];
    back(b);
  }

  /// b <- H^-1 e_i (N entries, overwritten). The forward solve starts at row i, where L^-1 e_i
  /// has its first nonzero.
  void solve_unit(int i, double* b) const {
    for (int j = 0; j < i; ++j) b[j] = 0.0;
    b[i] = inv_diag_[at(i)];
    for (int j = i + 1; j < N; ++j) b[j] = -detail::dot(row(j) + i, b + i, j - i) * inv_diag_[at(j)];
    back(b);
  }

  /// out = -H^-1 rhs (the first N entries; padding entries of out are -rhs's, i.e. 0).
  void negative_solve(const VectorP& rhs, VectorP& out) const {
    out = -rhs;
    solve(out.data());
  }

  /// L(i, j), i >= j, of the last successful factor (for tests).
  double l(int i, int j) const { return row(i)[j]; }

 private:
  static constexpr std::size_t kN = static_cast<std::size_t>(N);
  static std::size_t at(int i) { return static_cast<std::size_t>(i); }
  double* col(int j) { return &cols_[at(j) * kN]; }
  const double* col(int j) const { return &cols_[at(j) * kN]; }
  const double* row(int i) const { return &rows_[at(i) * kN]; }

  /// Column j of L from its updated column: pivot test, L(j, j) = sqrt(pivot), L(i, j) /= L(j, j).
  bool scale_pivot_column(int j, double pivot_floor) {
    double* c = col(j);
    const double pivot = c[j];
    if (!(pivot > pivot_floor)) return false;
    c[j] = std::sqrt(pivot);
    const double inv = 1.0 / c[j];
    inv_diag_[at(j)] = inv;
    for (int i = j + 1; i < N; ++i) c[i] *= inv;
    for (int i = j; i < N; ++i) rows_[at(i) * kN + at(j)] = c[i];
    return true;
  }

  /// In place: b <- L^-T b.
  void back(double* b) const {
    for (int i = N - 1; i >= 0; --i) {
      b[i] *= inv_diag_[at(i)];
      detail::axpy(b, -b[i], row(i), i);
    }
  }

  std::array<double, kN * kN> cols_{};              ///< L column-major lower (column j holds L(j..N-1, j)), N x N
  alignas(16) std::array<double, kN * kN> rows_{};  ///< the same L row-major (row i holds L(i, 0..i)), N x N
  std::array<double, kN> inv_diag_{};               ///< 1 / L(i, i), N
};

/// Why H could not be factored. A pivot of an SPD matrix carries a rounding error of about
/// N eps max diag(H), so a small pivot alone cannot tell a singular or very ill-conditioned H from
/// an indefinite one; H + delta I can: it is positive definite for every H whose eigenvalues are
/// all above -delta, and indefinite for every H with one below about -delta.
enum class HessianFailure : std::uint8_t {
  kIndefinite,       ///< H + delta I is not positive definite either, or H has no positive diagonal entry
  kIllConditioned,   ///< H + delta I is: H is positive semidefinite to within delta
};

/// The shift delta of classify_failure(): 16 (convexity_tol + N eps) max diag(H), well above both
/// the pivot floor and the rounding of the pivots.
template <int N>
double failure_shift(const Eigen::Matrix<double, N, N>& h, double convexity_tol) {
  double max_diag = 0.0;
  for (int i = 0; i < N; ++i) max_diag = h(i, i) > max_diag ? h(i, i) : max_diag;
  return 16.0 * (convexity_tol + N * std::numeric_limits<double>::epsilon()) * max_diag;
}

/// After a factor of h failed: factors h + delta I into `scratch` (whose previous content is
/// lost) and says which kind of failure it was. O(N^3 / 6); only on the failure path.
template <int N>
HessianFailure classify_failure(const Eigen::Matrix<double, N, N>& h, double convexity_tol,
                                CholeskyFactor<N>& scratch) {
  const double delta = failure_shift<N>(h, convexity_tol);
  if (!(delta > 0.0)) return HessianFailure::kIndefinite;  // no positive diagonal entry
  return scratch.factor(h, convexity_tol, delta) ? HessianFailure::kIllConditioned : HessianFailure::kIndefinite;
}

/// -H^-1 of an N x N symmetric matrix by the symmetric sweep operator (Gauss-Jordan on the SPD
/// matrix), on a copy padded to even size P so that every column is an aligned pair of lanes.
/// Two pivots per pass (a 2 x 2 block sweep: one read-modify-write of the matrix per pair). The
/// pivots p and s = r - q^2 / p of each 2 x 2 block are the LDL' pivots of H (Schur complements).
/// Cost: about N^3 / 2 multiply-add pairs on two-lane vectors. As accurate as Eigen's
/// LLT::solve(I) (|H^-1 H - I| = 5e-9 at condition 1e8, docs/qp.md).
template <int N>
class SweptInverse {
 public:
  static constexpr int kPad = N + (N % 2);                ///< N rounded up to even
  using VectorP = Eigen::Matrix<double, kPad, 1>;         ///< padded vector, P
  using MatrixP = Eigen::Matrix<double, kPad, kPad>;      ///< padded matrix, P x P
  using MatrixN = Eigen::Matrix<double, N, N>;            ///< N x N

  /// Sweeps h. False when a pivot is not above convexity_tol * max diag(h), or when no diagonal
  /// entry is positive; the matrix is then partly swept and must not be used.
  bool factor(const MatrixN& h, double convexity_tol) {
    double max_diag = 0.0;
    for (int i = 0; i < N; ++i) max_diag = h(i, i) > max_diag ? h(i, i) : max_diag;
    if (!(max_diag > 0.0)) return false;
    const double pivot_floor = convexity_tol * max_diag;
    double* a = sweep_.data();  // column-major P x P
    sweep_.template topLeftCorner<N, N>() = h.template selfadjointView<Eigen::Lower>();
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
    return true;
  }

  /// out = -H^-1 rhs (padding entries of rhs must be 0; those of out are then 0).
  void negative_solve(const VectorP& rhs, VectorP& out) const { out.noalias() = sweep_ * rhs; }

  /// Column i of -H^-1 (entries 0..N-1; -H^-1 is symmetric, so also its row i).
  const double* negative_inverse_column(int i) const { return sweep_.data() + at(i) * kP; }

 private:
  static constexpr std::size_t kP = static_cast<std::size_t>(kPad);
  static std::size_t at(int i) { return static_cast<std::size_t>(i); }

  MatrixP sweep_ = MatrixP::Identity();  ///< -H^-1 after factor() (-1 on the padding diagonal), P x P
  std::array<double, kP> pair_c0_{};     ///< first pivot column of the current pair (pair rows zeroed), P
  std::array<double, kP> pair_c1_{};     ///< second pivot column of the current pair (pair rows zeroed), P
  std::array<double, kP> pair_d0_{};     ///< first column of C B^-1, P
  std::array<double, kP> pair_d1_{};     ///< second column of C B^-1, P
};

}  // namespace usv::qp
