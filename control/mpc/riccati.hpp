#pragma once
/// Terminal ingredients of the quasi-infinite-horizon MPC (paper.md section 4, item 4):
/// the discrete algebraic Riccati equation, the discrete Lyapunov equation, and the level of
/// the terminal region. Fixed-size, allocation-free, every loop bounded.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <Eigen/LU>

namespace usv::mpc {

/// Outcome of an iterative matrix-equation solve.
enum class MatrixEquationStatus { kConverged, kNotConverged, kNotFinite };

/// In place: b <- W^-1 b with W's PartialPivLU, on a row-major right-hand side, row by row
/// (each step an axpy of a whole row). For 11 x 11 with 22 columns this takes 0.43 us against
/// 1.0 us for Eigen's solve(), whose blocked triangular kernel is built for large matrices
/// (docs/benchmarks.md).
template <int Nx, int Cols>
void lu_solve_rows(const Eigen::PartialPivLU<Eigen::Matrix<double, Nx, Nx>>& w,
                   Eigen::Matrix<double, Nx, Cols, Eigen::RowMajor>& b) {
  b = w.permutationP() * b;
  const Eigen::Matrix<double, Nx, Nx>& lu = w.matrixLU();
  for (int k = 0; k < Nx; ++k) {
    for (int i = k + 1; i < Nx; ++i) b.row(i) -= lu(i, k) * b.row(k);
  }
  for (int k = Nx - 1; k >= 0; --k) {
    b.row(k) *= 1.0 / lu(k, k);
    for (int i = 0; i < k; ++i) b.row(i) -= lu(i, k) * b.row(k);
  }
}

/// Solves X = A'XA - A'XB (R + B'XB)^-1 B'XA + Q with the structured doubling algorithm
/// (Chu, Fan, Lin and Wang 2004), quadratically convergent: at most max_iterations doublings,
/// stopping when the relative change of X is below tol, or when its square is (the next change
/// of the doubling is about the square of this one, times 0.1 to 0.3 here: docs/mpc.md). Returns
/// the gain K = -(R + B'XB)^-1 B'XA of the control law u = K x. Needs (A, B) stabilizable and
/// (A, Q^1/2) detectable.
template <int Nx, int Nu>
MatrixEquationStatus solve_dare(const Eigen::Matrix<double, Nx, Nx>& a, const Eigen::Matrix<double, Nx, Nu>& b,
                                const Eigen::Matrix<double, Nx, Nx>& q, const Eigen::Matrix<double, Nu, Nu>& r,
                                Eigen::Matrix<double, Nx, Nx>& x, Eigen::Matrix<double, Nu, Nx>& k,
                                int max_iterations = 60, double tol = 1e-13) {
  using MatX = Eigen::Matrix<double, Nx, Nx>;
  using RowMatX = Eigen::Matrix<double, Nx, Nx, Eigen::RowMajor>;
  const Eigen::Matrix<double, Nu, Nu> r_inv = r.inverse();
  MatX ak = a;
  MatX akt = a.transpose();  // A_k' kept too: every product below is then (row-major) x (column-major)
  MatX gk = b * r_inv * b.transpose();
  MatX hk = q;
  MatrixEquationStatus status = MatrixEquationStatus::kNotConverged;
  for (int it = 0; it < max_iterations; ++it) {
    // Coefficient-based products (lazyProduct) of a row-major left factor (a transposed view of
    // a column-major matrix) and a column-major right one: contiguous inner products, 0.23 us at
    // 11 x 11 against 0.31 us column x column; Eigen's GEMM kernel costs more in packing than it
    // saves at these sizes (docs/benchmarks.md). G and H are kept symmetric, so G' H = G H.
    const Eigen::PartialPivLU<MatX> w(MatX::Identity() + gk.transpose().lazyProduct(hk));
    Eigen::Matrix<double, Nx, 2 * Nx, Eigen::RowMajor> w_ag;  // (I + G H)^-1 [A G]
    w_ag << ak, gk;
    lu_solve_rows<Nx, 2 * Nx>(w, w_ag);
    const MatX w_a = w_ag.template leftCols<Nx>();
    const MatX w_g = w_ag.template rightCols<Nx>();
    const MatX h_a = hk.transpose().lazyProduct(ak);                 // H A
    const MatX h_next = hk + h_a.transpose().lazyProduct(w_a);       // H + A' H W^-1 A
    const RowMatX a_wg = akt.transpose().lazyProduct(w_g);           // A W^-1 G
    const MatX g_next = gk + a_wg.lazyProduct(akt);                  // G + A W^-1 G A'
    gk = 0.5 * (g_next + g_next.transpose());
    ak = akt.transpose().lazyProduct(w_a);                           // A W^-1 A
    akt = ak.transpose();
    const double change = (h_next - hk).norm();
    hk = 0.5 * (h_next + h_next.transpose());
    if (!hk.allFinite()) {
      status = MatrixEquationStatus::kNotFinite;
      break;
    }
    // norm() overflows to inf once |X| exceeds ~1e154 (its square does): no convergence then.
    const double scale = hk.norm();
    const double relative = scale > 0.0 ? change / scale : __builtin_huge_val();
    if (std::isfinite(scale) && (change <= tol * scale || relative * relative <= tol)) {
      status = MatrixEquationStatus::kConverged;
      break;
    }
  }
  x = hk;
  const Eigen::Matrix<double, Nu, Nu> s = r + b.transpose() * x * b;
  k = -s.partialPivLu().solve(b.transpose() * x * a);
  return status;
}

/// Solves A'PA - P + Q = 0 by Smith's doubling P <- P + A_k' P A_k, A_k <- A_k^2 (at most
/// max_iterations doublings, i.e. 2^max_iterations terms of the series). Converges iff the
/// spectral radius of A is below 1; kNotConverged otherwise.
template <int Nx>
MatrixEquationStatus solve_discrete_lyapunov(const Eigen::Matrix<double, Nx, Nx>& a,
                                             const Eigen::Matrix<double, Nx, Nx>& q,
                                             Eigen::Matrix<double, Nx, Nx>& p, int max_iterations = 64,
                                             double tol = 1e-15) {
  using MatX = Eigen::Matrix<double, Nx, Nx>;
  MatX ak = a;
  p = q;
  for (int it = 0; it < max_iterations; ++it) {
    const MatX at_p = ak.transpose().lazyProduct(p);
    const MatX term = at_p.lazyProduct(ak);
    p += term;
    const MatX a_sq = ak.lazyProduct(ak);
    ak = a_sq;
    if (!p.allFinite()) {
      return MatrixEquationStatus::kNotFinite;
    }
    // A_k = A^(2^k) must vanish: a sum that merely stops growing in relative terms can be the
    // divergent series of an unstable A.
    if (term.norm() <= tol * p.norm() && ak.norm() < 1e-6) {
      p = 0.5 * (p + p.transpose());
      return MatrixEquationStatus::kConverged;
    }
  }
  return MatrixEquationStatus::kNotConverged;
}

/// Largest a such that every c_i' xi <= b_i holds on {xi : xi' P xi <= a}, from the spreads
/// c_i' P^-1 c_i of the rows: a = min_i b_i^2 / spread_i (b_i >= 0; a row with b_i <= 0 gives a = 0).
template <int Rows>
double ellipsoid_level_from_spreads(const Eigen::Matrix<double, Rows, 1>& spreads,
                                    const Eigen::Matrix<double, Rows, 1>& bounds) {
  double level = __builtin_huge_val();
  for (int i = 0; i < Rows; ++i) {
    if (!(bounds[i] > 0.0)) {
      return 0.0;
    }
    if (spreads[i] > 0.0) {
      level = std::min(level, bounds[i] * bounds[i] / spreads[i]);
    }
  }
  return level;
}

/// c_i' P^-1 c_i for the rows c_i of `rows`; p_inverse is P^-1.
template <int Nx, int Rows>
Eigen::Matrix<double, Rows, 1> ellipsoid_spreads(const Eigen::Matrix<double, Nx, Nx>& p_inverse,
                                                 const Eigen::Matrix<double, Rows, Nx>& rows) {
  Eigen::Matrix<double, Rows, 1> spreads;
  for (int i = 0; i < Rows; ++i) spreads[i] = rows.row(i) * p_inverse * rows.row(i).transpose();
  return spreads;
}

/// Largest a such that every c_i' xi <= b_i holds on {xi : xi' P xi <= a} over the rows c_i of
/// `rows`. P must be positive definite; p_inverse is P^-1.
template <int Nx, int Rows>
double ellipsoid_level_inside_polytope(const Eigen::Matrix<double, Nx, Nx>& p_inverse,
                                       const Eigen::Matrix<double, Rows, Nx>& rows,
                                       const Eigen::Matrix<double, Rows, 1>& bounds) {
  return ellipsoid_level_from_spreads<Rows>(ellipsoid_spreads<Nx, Rows>(p_inverse, rows), bounds);
}

// The size the product solves (xi of condensing.hpp: 8 states and 3 inputs), compiled once in
// terminal_ingredients.cpp; a test of that size links it instead of compiling its own.
extern template MatrixEquationStatus solve_dare<11, 3>(const Eigen::Matrix<double, 11, 11>&,
                                                       const Eigen::Matrix<double, 11, 3>&,
                                                       const Eigen::Matrix<double, 11, 11>&,
                                                       const Eigen::Matrix<double, 3, 3>&,
                                                       Eigen::Matrix<double, 11, 11>&, Eigen::Matrix<double, 3, 11>&,
                                                       int, double);
extern template MatrixEquationStatus solve_discrete_lyapunov<11>(const Eigen::Matrix<double, 11, 11>&,
                                                                 const Eigen::Matrix<double, 11, 11>&,
                                                                 Eigen::Matrix<double, 11, 11>&, int, double);

}  // namespace usv::mpc
