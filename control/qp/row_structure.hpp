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
#include <cstdint>
#include <cstring>

#include "qp/qp_kernels.hpp"

namespace usv::qp {

template <int N, int M>
class RowStructure {
 public:
  static constexpr int kConstraints = N + M;  ///< bounds + rows; also the Gram column of a root's "parent"

  /// Re-derives the structure when `a` differs bitwise from the cached copy (so -0.0 against 0.0
  /// counts as a change), else O(1) beyond the comparison. False when A changed and has an
  /// entry that is not finite or beyond kMaxDataMagnitude (the cached copy was checked when it
  /// was taken); the structure is then invalid until the next successful update. A row is
  /// classified again only when its own entries changed or, for a row whose class depends on
  /// earlier rows (a cumulative row's parent, a 0/1 row without one), an earlier row's entries
  /// or class did: an LTV QP whose dense rows change keeps its cumulative rows' structure.
  bool update(const Eigen::Matrix<double, M, N>& a) {
    if constexpr (M > 0) {
      // Bitwise (libc's vectorized memcmp: 0.2 us at 60 x 60 against 1 us for an element loop).
      // NOLINTNEXTLINE(bugprone-suspicious-memory-comparison,cert-exp42-c,cert-flp37-c): the bits are the test
      if (valid_ && std::memcmp(cache_.data(), a.data(), sizeof(double) * kM * kN) == 0) return true;
      const bool was_valid = valid_;
      valid_ = false;
      if (!detail::all_within_magnitude(a.data(), M * N)) return false;
      // Which rows changed, from A's columns (contiguous) against the cached copy.
      row_changed_.fill(was_valid ? 0U : 1U);
      for (int j = 0; j < N; ++j) {
        detail::copy_marking_differences(a.data() + at(j) * kM, cache_.data() + at(j) * kM, row_changed_.data(), M);
      }
      bool earlier_changed = !was_valid;  // an earlier row's entries or class changed
      structured_rows_ = 0;
      for (int r = 0; r < M; ++r) {
        const bool changed = row_changed_[at(r)] != 0;
        if (changed) {
          for (int j = 0; j < N; ++j) rows_[at(r) * kN + at(j)] = a(r, j);
        }
        const bool depends_on_earlier = kind_[at(r)] == RowKind::kChained || kind_[at(r)] == RowKind::kUnmatched;
        if (changed || (earlier_changed && depends_on_earlier)) {
          const RowKind kind_before = kind_[at(r)];
          const int parent_before = parent_[at(r)];
          classify_row(r);
          earlier_changed =
              earlier_changed || changed || kind_before != kind_[at(r)] || parent_before != parent_[at(r)];
        }
        structured_rows_ += unit_[at(r)] >= 0 ? 1 : 0;
      }
      list_rows();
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
    for (int t = 0; t < chain_count_; ++t) {  // a parent precedes its children
      const int r = chain_rows_[at(t)];
      const int p = parent_[at(r)];
      v[N + r] = (p >= 0 ? v[N + p] : 0.0) + x[unit_[at(r)]];
    }
    dense_values(x, v);
  }

  /// v[N + r] = a_r' x for the dense rows r only, two rows per pass over x (as dot() would).
  void dense_values(const double* x, double* v) const {
    int t = 0;
    for (; t + 2 <= dense_count_; t += 2) {
      const int r0 = dense_rows_[at(t)];
      const int r1 = dense_rows_[at(t + 1)];
      detail::dot2(row(r0), row(r1), x, N, v[N + r0], v[N + r1]);
    }
    if (t < dense_count_) v[N + dense_rows_[at(t)]] = detail::dot(row(dense_rows_[at(t)]), x, N);
  }

 private:
  static constexpr std::size_t kN = static_cast<std::size_t>(N);
  static constexpr std::size_t kM = static_cast<std::size_t>(M);
  static std::size_t at(int i) { return static_cast<std::size_t>(i); }

  /// What a row is, and whether its class depends on the rows before it.
  enum class RowKind : std::uint8_t {
    kDense,      ///< an entry other than 0 or 1, or no nonzero: dense by its own entries
    kUnit,       ///< a single 1: cumulative by its own entries
    kChained,    ///< an earlier cumulative row plus a unit vector (depends on that row)
    kUnmatched,  ///< 0/1 entries but no earlier row to extend: dense, until one appears
  };

  /// Kind, parent and unit column of row r from its entries and the earlier rows' classes:
  /// O(N) for a dense row (it stops at its first entry other than 0 and 1), O(r N) to find a parent.
  void classify_row(int r) {
    const double* rr = row(r);
    parent_[at(r)] = -1;
    unit_[at(r)] = -1;
    kind_[at(r)] = RowKind::kDense;
    int nnz = 0;
    int last = -1;
    for (int j = 0; j < N; ++j) {
      if (rr[j] == 0.0) continue;
      if (rr[j] != 1.0) return;  // dense
      ++nnz;
      last = j;
    }
    if (nnz == 0) return;  // a zero row: dense (its Gram entries are 0)
    if (nnz == 1) {
      unit_[at(r)] = last;
      kind_[at(r)] = RowKind::kUnit;
      return;
    }
    kind_[at(r)] = RowKind::kUnmatched;
    for (int s = r - 1; s >= 0; --s) {
      if (unit_[at(s)] < 0) continue;
      const double* other = row(s);
      bool match = other[last] == 0.0;
      for (int j = 0; j < N && match; ++j) match = (j == last) || (other[j] == rr[j]);
      if (match) {
        parent_[at(r)] = s;
        unit_[at(r)] = last;
        kind_[at(r)] = RowKind::kChained;
        return;
      }
    }
  }

  /// The lists of cumulative and dense rows from the classes, O(M).
  void list_rows() {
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
  std::array<RowKind, kM> kind_{};       ///< class of each row (valid while valid_), M
  std::array<std::uint64_t, kM> row_changed_{};  ///< nonzero: the row's bits changed at this update, M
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
