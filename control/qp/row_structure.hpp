#pragma once
/// Structure of the general rows A (M x N) of a QP, cached across solves while A is bitwise
/// unchanged (docs/qp.md, step 3). A row whose entries are all 0 or 1 and that is a single unit
/// vector, or an earlier such row plus the unit vector of its own last nonzero column, is
/// *cumulative*: its values and its Gram entries follow from the parent's in O(1) per column.
/// Any other row is *dense* (correct, slower). The condensed MPC's absolute-input rows are all
/// cumulative: each adds the next increment of its input channel.
#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstring>

#include "qp/qp_kernels.hpp"

namespace usv::qp {

template <int N, int M>
class RowStructure {
 public:
  static constexpr int kConstraints = N + M;  ///< bounds + rows; also the Gram column of a root's "parent"

  /// Re-derives the structure when `a` differs bitwise from the cached copy (so -0.0 against 0.0
  /// counts as a change), else O(1) beyond the comparison. False when A changed and has a
  /// non-finite entry (the cached copy was checked when it was taken); the structure is then
  /// invalid until the next successful update.
  bool update(const Eigen::Matrix<double, M, N>& a) {
    if constexpr (M > 0) {
      // Bitwise (libc's vectorized memcmp: 0.2 us at 60 x 60 against 1 us for an element loop).
      // NOLINTNEXTLINE(bugprone-suspicious-memory-comparison,cert-exp42-c,cert-flp37-c): the bits are the test
      if (valid_ && std::memcmp(cache_.data(), a.data(), sizeof(double) * kM * kN) == 0) return true;
      valid_ = false;
      if (!detail::all_finite(a.data(), M * N)) return false;
      cache_ = a;
      for (int r = 0; r < M; ++r) {
        for (int j = 0; j < N; ++j) rows_[at(r) * kN + at(j)] = a(r, j);
      }
      classify();
      valid_ = true;
    }
    return true;
  }

  /// Row r of A, row-major (N entries).
  const double* row(int r) const { return &rows_[at(r) * kN]; }
  /// Earlier cumulative row that row r extends, or -1 (a unit row, or a dense row).
  int parent(int r) const { return parent_[at(r)]; }
  /// The unit column row r adds to its parent (or is), or -1 for a dense row.
  int unit(int r) const { return unit_[at(r)]; }
  /// Gram column of row r's parent: N + parent, or N + M (a column kept at 0) for a root.
  int source(int r) const { return source_[at(r)]; }
  /// Number of cumulative rows; chain_row(t), t < chain_count(), lists them in increasing order,
  /// so a parent always precedes its children.
  int chain_count() const { return chain_count_; }
  int chain_row(int t) const { return chain_rows_[at(t)]; }
  /// Number of dense rows; dense_row(t), t < dense_count(), lists them.
  int dense_count() const { return dense_count_; }
  int dense_row(int t) const { return dense_rows_[at(t)]; }
  /// Rows recognised as cumulative (0..M).
  int structured_rows() const { return structured_rows_; }

  /// v = Abar x = [x; A x] (N + M entries) from the structure: O(1) per cumulative row, O(N) per
  /// dense row. x has N entries.
  void values(const double* x, double* v) const {
    for (int i = 0; i < N; ++i) v[i] = x[i];
    for (int r = 0; r < M; ++r) {
      const int u = unit_[at(r)];
      if (u >= 0) {
        const int p = parent_[at(r)];
        v[N + r] = (p >= 0 ? v[N + p] : 0.0) + x[u];
      } else {
        v[N + r] = detail::dot(row(r), x, N);
      }
    }
  }

 private:
  static constexpr std::size_t kN = static_cast<std::size_t>(N);
  static constexpr std::size_t kM = static_cast<std::size_t>(M);
  static std::size_t at(int i) { return static_cast<std::size_t>(i); }

  /// Parent and unit column of every row, then the lists. O(M^2 N) in the worst case, once per A.
  void classify() {
    structured_rows_ = 0;
    for (int r = 0; r < M; ++r) {
      const double* rr = row(r);
      parent_[at(r)] = -1;
      unit_[at(r)] = -1;
      bool binary = true;
      int nnz = 0;
      int last = -1;
      for (int j = 0; j < N; ++j) {
        binary = binary && (rr[j] == 0.0 || rr[j] == 1.0);
        if (rr[j] != 0.0) {
          ++nnz;
          last = j;
        }
      }
      if (!binary || nnz == 0) continue;  // dense (or zero) row
      if (nnz == 1) {
        unit_[at(r)] = last;
        ++structured_rows_;
        continue;
      }
      for (int s = r - 1; s >= 0; --s) {
        if (unit_[at(s)] < 0) continue;
        const double* other = row(s);
        bool match = other[last] == 0.0;
        for (int j = 0; j < N && match; ++j) match = (j == last) || (other[j] == rr[j]);
        if (match) {
          parent_[at(r)] = s;
          unit_[at(r)] = last;
          ++structured_rows_;
          break;
        }
      }
    }
    chain_count_ = 0;
    dense_count_ = 0;
    for (int r = 0; r < M; ++r) {
      if (unit_[at(r)] >= 0) {
        chain_rows_[at(chain_count_++)] = r;
        source_[at(r)] = parent_[at(r)] >= 0 ? N + parent_[at(r)] : kConstraints;
      } else {
        dense_rows_[at(dense_count_++)] = r;
      }
    }
  }

  Eigen::Matrix<double, M, N> cache_ = Eigen::Matrix<double, M, N>::Zero();  ///< copy of A (change test), M x N
  std::array<double, kM * kN> rows_{};   ///< copy of A row-major, M x N
  std::array<int, kM> parent_{};         ///< earlier row that this row extends, or -1, M
  std::array<int, kM> unit_{};           ///< unit column added to the parent, or -1 for a dense row, M
  std::array<int, kM> source_{};         ///< Gram column of the parent (N + parent), or N + M for a root, M
  std::array<int, kM> chain_rows_{};     ///< cumulative rows in increasing order, chain_count_ of M
  std::array<int, kM> dense_rows_{};     ///< dense rows, dense_count_ of M
  int chain_count_ = 0;                  ///< number of cumulative rows
  int dense_count_ = 0;                  ///< number of dense rows
  int structured_rows_ = 0;              ///< rows with unit_ >= 0
  bool valid_ = false;                   ///< rows_ and the structure describe cache_
};

}  // namespace usv::qp
