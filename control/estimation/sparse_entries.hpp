#pragma once
/// The nonzero entries of a fixed-size square matrix, for products with dense matrices and
/// vectors in O(nnz N) instead of O(N^3): the process model's Jacobian has 26 nonzeros of 144.
/// Fixed capacity N x N (every matrix fits), no heap.
#include <Eigen/Core>
#include <array>

namespace usv::est {

// Not value-initialized: entries beyond count_ are never read, and one is built per
// propagation step (zeroing N x N entries there would cost more than the product saves).
template <int N>
class SparseEntries {  // NOLINT(cppcoreguidelines-pro-type-member-init)
 public:
  using RowMajorMatrix = Eigen::Matrix<double, N, N, Eigen::RowMajor>;
  using Vector = Eigen::Matrix<double, N, 1>;

  /// Collects the nonzero entries of a, column by column.
  template <int Rows, int Cols>
  void assign(const Eigen::Matrix<double, Rows, Cols>& a) {
    static_assert(Rows <= N && Cols <= N, "a block of the N x N matrix");
    count_ = 0;
    add(a);
  }

  /// Adds the nonzero entries of a (Rows x Cols, at the top left) to those collected.
  template <int Rows, int Cols>
  void add(const Eigen::Matrix<double, Rows, Cols>& a) {
    for (int j = 0; j < Cols; ++j) {
      for (int i = 0; i < Rows; ++i) {
        if (a(i, j) != 0.0) add(i, j, a(i, j));
      }
    }
  }

  /// Adds one entry (a position not yet listed; at most N x N entries in all).
  void add(int row, int col, double value) {
    Entry& e = entries_[static_cast<std::size_t>(count_++)];
    e.row = row;
    e.col = col;
    e.value = value;
  }

  /// out += scale * A * m, row by row (rows of a row-major m are contiguous).
  void multiply_add(double scale, const RowMajorMatrix& m, RowMajorMatrix& out) const {
    for (int e = 0; e < count_; ++e) {
      const Entry& x = entries_[static_cast<std::size_t>(e)];
      out.row(x.row).noalias() += (scale * x.value) * m.row(x.col);
    }
  }

  /// out += scale * A * v.
  void multiply_add(double scale, const Vector& v, Vector& out) const {
    for (int e = 0; e < count_; ++e) {
      const Entry& x = entries_[static_cast<std::size_t>(e)];
      out[x.row] += scale * x.value * v[x.col];
    }
  }

  /// A * diag(d) as a dense row-major matrix.
  RowMajorMatrix times_diagonal(const Vector& d) const {
    RowMajorMatrix out = RowMajorMatrix::Zero();
    for (int e = 0; e < count_; ++e) {
      const Entry& x = entries_[static_cast<std::size_t>(e)];
      out(x.row, x.col) = x.value * d[x.col];
    }
    return out;
  }

  /// Number of nonzero entries.
  int size() const { return count_; }

 private:
  struct Entry {
    int row;
    int col;
    double value;
  };
  // Left uninitialized (this is built in every substep): only the first count_ are ever read.
  std::array<Entry, static_cast<std::size_t>(N) * N> entries_;  ///< the first count_ are used
  int count_ = 0;
};

}  // namespace usv::est
