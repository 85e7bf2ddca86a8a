#pragma once
/// Heading invariance of the terminal ingredients.
///
/// The model's Jacobian depends on the heading psi only through the position rows, which are
/// R(psi) times their value at psi = 0 (positions enter no equation). With T = blkdiag(R(psi), I),
/// A(psi) = T A(0) T' and T' B = B; when Q weighs x and y alike, T' Q T = Q too. The Riccati and
/// Lyapunov solutions then rotate the same way, P(psi) = T P(0) T', K(psi) = K(0) T', and the
/// terminal level is unchanged. So they are computed once at psi = 0 and rotated.
#include <Eigen/Core>
#include <cmath>

#include "model/vessel_types.hpp"

namespace usv::mpc {

/// cos and sin of the heading, the rotation of the (x, y) pair.
struct HeadingRotation {
  double c = 1.0;
  double s = 0.0;
  static HeadingRotation of(double psi_rad) { return {std::cos(psi_rad), std::sin(psi_rad)}; }
};

/// M <- T M (rows x, y).
template <class Derived>
void rotate_rows_xy(Eigen::MatrixBase<Derived>& m, HeadingRotation t) {
  for (int col = 0; col < m.cols(); ++col) {
    const double mx = m(kX, col);
    const double my = m(kY, col);
    m(kX, col) = t.c * mx - t.s * my;
    m(kY, col) = t.s * mx + t.c * my;
  }
}

/// M <- M T' (columns x, y).
template <class Derived>
void rotate_cols_xy(Eigen::MatrixBase<Derived>& m, HeadingRotation t) {
  for (int row = 0; row < m.rows(); ++row) {
    const double mx = m(row, kX);
    const double my = m(row, kY);
    m(row, kX) = t.c * mx - t.s * my;
    m(row, kY) = t.s * mx + t.c * my;
  }
}

}  // namespace usv::mpc
