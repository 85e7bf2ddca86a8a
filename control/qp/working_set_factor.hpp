#pragma once
/// The working set W of the dual active-set method and the factor of its oriented Gram matrix,
/// G^_WW = L D L' (unit lower L, diagonal D), with G^_qr = s_q s_r G(i_q, i_r) for entries q, r
/// holding constraints i_q, i_r with orientations s (+1 upper, -1 lower). Entries are appended
/// by candidate() + commit() (one forward solve, O(|W|^2)) and removed by remove() (rank-one
/// update of the trailing factor, O(|W|^2)): the factor is never recomputed from scratch.
/// Each entry carries its multiplier, which moves with it. At most N entries over C constraints.
#include <array>
#include <cstddef>

#include "qp/qp_kernels.hpp"

namespace usv::qp {

template <int N, int C>
class WorkingSetFactor {
 public:
  static constexpr int kMaxEntries = N;  ///< at most N linearly independent constraints

  /// Empties W (every constraint outside it).
  void clear() {
    k_ = 0;
    pos_.fill(-1);
  }

  /// |W|, 0..N.
  int size() const { return k_; }
  /// Constraint held by entry q < size().
  int index(int q) const { return idx_[at(q)]; }
  /// Orientation of entry q: +1 upper side, -1 lower side (an equality keeps the side it entered with).
  double sign(int q) const { return sign_[at(q)]; }
  /// Entry q is an equality (its multiplier may take either sign).
  bool is_equality(int q) const { return free_[at(q)]; }
  /// Oriented multiplier of entry q (>= 0 for inequalities at a dual-feasible point).
  double& lambda(int q) { return lambda_[at(q)]; }
  double lambda(int q) const { return lambda_[at(q)]; }
  /// All multipliers, size() of them (for vector loops).
  double* lambdas() { return lambda_.data(); }
  /// Entry of constraint i in W, or -1.
  int position(int i) const { return pos_[at(i)]; }

  /// Candidate row for constraint p with orientation sign: from row p of the Gram matrix
  /// (gram_p[i] = G(p, i) for every constraint i of W and for p itself), writes l = L(k, 0..k-1)
  /// into candidate_row() and returns the pivot G_pp - l' D l. O(k^2), k = size().
  double candidate(int p, double sign, const double* gram_p) {
    double* y = row(k_);
    for (int q = 0; q < k_; ++q) y[q] = sign * sign_[at(q)] * gram_p[idx_[at(q)]];
    double pivot = gram_p[p];
    for (int q = 0; q < k_; ++q) {
      const double yq = y[q] - detail::dot(row(q), y, q);
      y[q] = yq;
    }
    for (int q = 0; q < k_; ++q) {
      const double lq = y[q] * dinv_[at(q)];
      pivot -= lq * y[q];
      y[q] = lq;
    }
    return pivot;
  }

  /// The row written by the last candidate(), size() entries.
  const double* candidate_row() const { return row(k_); }

  /// Appends the last candidate() as entry size(): constraint p, orientation sign, its pivot,
  /// whether it is an equality, and its multiplier. Requires size() < N.
  void commit(int p, double sign, double pivot, bool equality, double lambda) {
    idx_[at(k_)] = p;
    sign_[at(k_)] = sign;
    free_[at(k_)] = equality;
    d_[at(k_)] = pivot;
    dinv_[at(k_)] = 1.0 / pivot;
    lambda_[at(k_)] = lambda;
    pos_[at(p)] = k_;
    ++k_;
  }

  /// Removes entry q; later entries move up one place and the trailing factor gets the rank-one
  /// update L22 D2 L22' + alpha w w' (Gill, Golub, Murray & Saunders 1974, method C1). O(k^2).
  void remove(int q) {
    const int tail = k_ - 1 - q;
    for (int i = 0; i < tail; ++i) tmp_[at(i)] = row(q + 1 + i)[q];
    double alpha = d_[at(q)];
    pos_[at(idx_[at(q)])] = -1;
    for (int i = q + 1; i < k_; ++i) {
      double* src = row(i);
      double* dst = row(i - 1);
      for (int j = 0; j < q; ++j) dst[j] = src[j];
      for (int j = q + 1; j < i; ++j) dst[j - 1] = src[j];
      d_[at(i - 1)] = d_[at(i)];
      dinv_[at(i - 1)] = dinv_[at(i)];
      idx_[at(i - 1)] = idx_[at(i)];
      sign_[at(i - 1)] = sign_[at(i)];
      free_[at(i - 1)] = free_[at(i)];
      lambda_[at(i - 1)] = lambda_[at(i)];
      pos_[at(idx_[at(i - 1)])] = i - 1;
    }
    --k_;
    for (int j = 0; j < tail; ++j) {
      const int jj = q + j;
      const double p = tmp_[at(j)];
      const double d_old = d_[at(jj)];
      const double d_new = d_old + alpha * p * p;
      const double inv_new = 1.0 / d_new;
      const double beta = p * alpha * inv_new;
      alpha = d_old * alpha * inv_new;
      d_[at(jj)] = d_new;
      dinv_[at(jj)] = inv_new;
      for (int i = j + 1; i < tail; ++i) {
        double& lij = row(q + i)[jj];
        tmp_[at(i)] -= p * lij;
        lij += beta * tmp_[at(i)];
      }
    }
  }

  /// In place: b <- L^-T b over the first size() entries (unit upper solve).
  void back(double* b) const {
    for (int q = k_ - 1; q > 0; --q) detail::axpy(b, -b[q], row(q), q);
  }

  /// In place: b <- (L D L')^-1 b over the first size() entries.
  void solve(double* b) const {
    for (int q = 1; q < k_; ++q) b[q] -= detail::dot(row(q), b, q);
    for (int q = 0; q < k_; ++q) b[q] *= dinv_[at(q)];
    back(b);
  }

  /// L(q, j), j < q < size(), and D(q) (for tests).
  double l(int q, int j) const { return row(q)[j]; }
  double d(int q) const { return d_[at(q)]; }

 private:
  static constexpr std::size_t kN = static_cast<std::size_t>(N);
  static constexpr std::size_t kC = static_cast<std::size_t>(C);
  static std::size_t at(int i) { return static_cast<std::size_t>(i); }
  double* row(int q) { return &l_[at(q) * kN]; }
  const double* row(int q) const { return &l_[at(q) * kN]; }

  int k_ = 0;                               ///< |W|, 0..N
  std::array<int, kN> idx_{};               ///< constraint of entry q, |W|
  std::array<double, kN> sign_{};           ///< orientation +1 upper / -1 lower, |W|
  std::array<bool, kN> free_{};             ///< equality constraint (multiplier of either sign), |W|
  std::array<int, kC> pos_{};               ///< entry of constraint i in W, or -1; C
  std::array<double, (kN + 1) * kN> l_{};   ///< unit lower L (row q holds L(q, 0..q-1)), (N + 1) x N row-major;
                                            ///< row |W| holds the candidate row
  std::array<double, kN> d_{};              ///< D, |W|
  std::array<double, kN> dinv_{};           ///< 1 / D, |W|
  std::array<double, kN> lambda_{};         ///< oriented multipliers, |W|
  std::array<double, kN> tmp_{};            ///< scratch of remove(), |W|
};

}  // namespace usv::qp
