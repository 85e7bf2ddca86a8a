#pragma once
/// Condensing of the incremental LTI prediction of QihMpc, using its structure.
///
/// With x(s+1) = A x(s) + B tau(s) + c(s) and tau(s) = tau(k-1) + sum_{i <= min(s, Nc-1)} dtau_i,
/// the increment dtau_i moves x(s) by S_{s-i} dtau_i for s > i, where S_n = sum_{j<n} A^j B is the
/// step response (S_0 = 0). The sensitivities are block Toeplitz, so a Hessian block (i, j),
/// j >= i, depends on d = j - i and on how many stages follow j:
///     H_ij = sum_{m=1}^{Np-1-j} S_{m+d}' Q S_m,
/// a running sum over m for each d. With Q diagonal that is O(Nc Np) 3 x 3 products instead of
/// Np dense 3Nc x 8 x 3Nc ones (docs/benchmarks.md). Fixed-size, no heap.
#include <Eigen/Core>
#include <array>

#include "model/vessel_types.hpp"

namespace usv::mpc {

inline constexpr int kXiDim = kStateDim + kInputDim;  ///< xi = [chi_err; tau_err(k-1)], 11

using InputBlock = Eigen::Matrix<double, kInputDim, kInputDim>;

/// S_0 .. S_Np of the step response: S_{n+1} = A S_n + B.
template <int Np>
void step_responses(const StateJacobian& a, const InputJacobian& b, std::array<InputJacobian, Np + 1>& s) {
  s[0].setZero();
  for (int n = 0; n < Np; ++n) s[static_cast<std::size_t>(n) + 1].noalias() = a * s[static_cast<std::size_t>(n)] + b;
}

/// Stage and terminal parts of the condensed cost
///   sum_{s=1}^{Np-1} e(s)' Q e(s) + xi(Np)' P xi(Np) + sum_i dtau_i' R dtau_i,
/// with e(s) = free(s) + sum_i S_{s-i} dtau_i - chi_d(s) and xi(Np) = [e(Np); tau(Np-1) - tau_d(Np-1)],
/// as 1/2 U' H U + g' U + const (H = 2 (...), g = 2 (...), the QpProblem convention).
/// The Hessian H depends on the model (S), Q, R and P only; condensed_gradient below adds the
/// errors. A step that holds its model (QihMpc, PredictionReuse) keeps H and forms only g.
template <int Np, int Nc>
void condensed_hessian(const std::array<InputJacobian, Np + 1>& s, const State& q_diagonal, const Input& r_diagonal,
                       const Eigen::Matrix<double, kXiDim, kXiDim>& p,
                       Eigen::Matrix<double, kInputDim * Nc, kInputDim * Nc>& h) {
  static_assert(Nc >= 1 && Nc <= Np, "control horizon must be within the prediction horizon");
  const auto at = [](int n) { return static_cast<std::size_t>(n); };
  std::array<InputJacobian, Np> qs;  // Q S_m, m = 1 .. Np-1 (index 0 unused)
  for (int m = 1; m < Np; ++m) qs[at(m)] = q_diagonal.asDiagonal() * s[at(m)];
  // Stage part, upper blocks, by the running sums over m for each offset d.
  for (int d = 0; d < Nc; ++d) {
    InputBlock acc = InputBlock::Zero();
    int m = 0;
    for (int j = Nc - 1; j >= d; --j) {
      while (m < Np - 1 - j) {
        ++m;
        acc += s[at(m + d)].transpose().lazyProduct(qs[at(m)]);
      }
      h.template block<kInputDim, kInputDim>(kInputDim * (j - d), kInputDim * j) = acc;
    }
  }
  // Terminal part: the sensitivity of xi(Np) to dtau_j is [S_{Np-j}; I]; P [S; I] is kept as
  // its 8 x 3 and 3 x 3 parts, plain fixed-size matrices (a product with a block of an 11 x 3
  // went to Eigen's general GEMM kernel: 12 % of a formation step). Every product is a
  // transposed (row-major) view times a column-major matrix, i.e. contiguous inner products:
  // P's left columns are read as its top rows transposed (P is symmetric). That halved the
  // terminal part against products with a column-major left factor (docs/benchmarks.md).
  std::array<InputJacobian, Nc> p_sens_top;
  std::array<InputBlock, Nc> p_sens_bottom;
  for (int j = 0; j < Nc; ++j) {
    const Eigen::Matrix<double, kXiDim, kInputDim> ps =
        p.template topRows<kStateDim>().transpose().lazyProduct(s[at(Np - j)]) + p.template rightCols<kInputDim>();
    p_sens_top[at(j)] = ps.template topRows<kStateDim>();
    p_sens_bottom[at(j)] = ps.template bottomRows<kInputDim>();
  }
  for (int i = 0; i < Nc; ++i) {
    const InputJacobian& si = s[at(Np - i)];
    for (int j = i; j < Nc; ++j) {
      const InputBlock block = si.transpose().lazyProduct(p_sens_top[at(j)]) + p_sens_bottom[at(j)];
      h.template block<kInputDim, kInputDim>(kInputDim * i, kInputDim * j) += block;
    }
    for (int k = 0; k < kInputDim; ++k) h(kInputDim * i + k, kInputDim * i + k) += r_diagonal[k];
  }
  // Mirror the upper blocks and scale: H = 2 (...).
  for (int c = 0; c < kInputDim * Nc; ++c) {
    for (int r = 0; r < c; ++r) {
      h(r, c) *= 2.0;
      h(c, r) = h(r, c);
    }
    h(c, c) *= 2.0;
  }
}

/// The gradient of the cost above: g_i = 2 (sum_{t>i} S_{t-i}' Q e(t) + [S_{Np-i}; I]' P xi_free).
/// free_error(s) = free(s) - chi_d(s) for s = 0 .. Np; tau_error = tau(k-1) - tau_d(Np-1).
template <int Np, int Nc>
void condensed_gradient(const std::array<InputJacobian, Np + 1>& s, const State& q_diagonal,
                        const Eigen::Matrix<double, kXiDim, kXiDim>& p, const std::array<State, Np + 1>& free_error,
                        const Input& tau_error, Eigen::Matrix<double, kInputDim * Nc, 1>& g) {
  const auto at = [](int n) { return static_cast<std::size_t>(n); };
  std::array<State, Np> qe;
  for (int t = 1; t < Np; ++t) qe[at(t)] = q_diagonal.cwiseProduct(free_error[at(t)]);
  Eigen::Matrix<double, kXiDim, 1> xi_free;
  xi_free << free_error[at(Np)], tau_error;
  const Eigen::Matrix<double, kXiDim, 1> p_xi = p * xi_free;
  for (int i = 0; i < Nc; ++i) {
    Input gi = s[at(Np - i)].transpose().lazyProduct(p_xi.template head<kStateDim>()) + p_xi.template tail<kInputDim>();
    for (int t = i + 1; t < Np; ++t) gi += s[at(t - i)].transpose().lazyProduct(qe[at(t)]);
    g.template segment<kInputDim>(kInputDim * i) = 2.0 * gi;
  }
}

/// Both: H and g of the condensed cost.
template <int Np, int Nc>
void condensed_cost(const std::array<InputJacobian, Np + 1>& s, const State& q_diagonal, const Input& r_diagonal,
                    const Eigen::Matrix<double, kXiDim, kXiDim>& p, const std::array<State, Np + 1>& free_error,
                    const Input& tau_error, Eigen::Matrix<double, kInputDim * Nc, kInputDim * Nc>& h,
                    Eigen::Matrix<double, kInputDim * Nc, 1>& g) {
  condensed_hessian<Np, Nc>(s, q_diagonal, r_diagonal, p, h);
  condensed_gradient<Np, Nc>(s, q_diagonal, p, free_error, tau_error, g);
}

}  // namespace usv::mpc
