#pragma once
// Shared helpers of the QP tests: seeded random problems and an independent KKT checker.
#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include "qp/qp_solver.hpp"
#include "test_linalg.hpp"

namespace usv::qp::test {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// Kinds of random rows.
enum class RowKind { kDense, kCumulative };

/// Options of the random generator.
struct RandomOptions {
  double h_condition = 1e2;      ///< target condition number of H
  double infinite_share = 0.15;  ///< share of bound sides set to +-inf
  double equality_share = 0.05;  ///< share of rows made equalities (at a feasible point)
  RowKind rows = RowKind::kDense;
  bool box_on_all = false;       ///< every variable gets finite bounds
};

/// Random SPD matrix with eigenvalues spread log-uniformly over [1, condition] (test_linalg.hpp).
template <int N>
Eigen::Matrix<double, N, N> random_spd(std::mt19937_64& rng, double condition) {
  Eigen::Matrix<double, N, N> h;
  usv::test::random_spd_into(rng, condition, h);
  return h;
}

/// A random strictly convex QP that is feasible by construction (x0 satisfies every constraint).
template <int N, int M>
void random_qp(std::mt19937_64& rng, const RandomOptions& opt, QpProblem<N, M>& qp) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  qp.H = random_spd<N>(rng, opt.h_condition);
  for (int i = 0; i < N; ++i) qp.g(i) = 3.0 * normal(rng);
  Eigen::Matrix<double, N, 1> x0;
  for (int i = 0; i < N; ++i) x0(i) = 0.5 * normal(rng);
  for (int i = 0; i < N; ++i) {
    qp.lb(i) = x0(i) - 0.05 - unit(rng);
    qp.ub(i) = x0(i) + 0.05 + unit(rng);
    if (!opt.box_on_all) {
      if (unit(rng) < opt.infinite_share) qp.lb(i) = -kInf;
      if (unit(rng) < opt.infinite_share) qp.ub(i) = kInf;
    }
  }
  for (int r = 0; r < M; ++r) {
    if (opt.rows == RowKind::kCumulative) {
      // Cumulative sums over a stride of 3 channels, as in the condensed MPC.
      qp.A.row(r).setZero();
      const int channel = r % 3;
      const int depth = r / 3;
      for (int k = 0; k <= depth; ++k) {
        const int col = (channel + 3 * k) % N;
        qp.A(r, col) = 1.0;
      }
    } else {
      for (int j = 0; j < N; ++j) qp.A(r, j) = normal(rng);
    }
    double ax0 = 0.0;
    for (int j = 0; j < N; ++j) ax0 += qp.A(r, j) * x0(j);
    qp.lbA(r) = ax0 - 0.05 - 2.0 * unit(rng);
    qp.ubA(r) = ax0 + 0.05 + 2.0 * unit(rng);
    const double u = unit(rng);
    if (u < opt.equality_share) {
      qp.lbA(r) = ax0;
      qp.ubA(r) = ax0;
    } else {
      if (unit(rng) < opt.infinite_share) qp.lbA(r) = -kInf;
      if (unit(rng) < opt.infinite_share) qp.ubA(r) = kInf;
    }
  }
}

/// Worst scaled KKT residuals of (x, multipliers) for qp.
struct KktReport {
  double stationarity = 0.0;     ///< |Hx + g + lam_b + A' lam_A|_inf / (1 + |H|_inf |x|_inf + |g|_inf + |A'lam|)
  double primal = 0.0;           ///< max bound excess / (1 + |bound|)
  double dual = 0.0;             ///< max multiplier of the wrong sign for its side / (1 + |lam|_inf)
  double complementarity = 0.0;  ///< max |lam_i| slack_i / ((1 + |lam|_inf)(1 + |v|_inf))
  double worst() const {
    return std::max(std::max(stationarity, primal), std::max(dual, complementarity));
  }
};

/// Independent KKT evaluation (dense Eigen arithmetic, no solver internals).
template <int N, int M>
KktReport kkt(const QpProblem<N, M>& qp, const Eigen::Matrix<double, N, 1>& x, const Eigen::Matrix<double, N, 1>& lb_mult,
              const Eigen::Matrix<double, M, 1>& row_mult) {
  KktReport rep;
  const Eigen::Matrix<double, N, 1> hx = qp.H * x;
  Eigen::Matrix<double, N, 1> at_lam = lb_mult;
  if constexpr (M > 0) at_lam += qp.A.transpose() * row_mult;
  const Eigen::Matrix<double, N, 1> res = hx + qp.g + at_lam;
  rep.stationarity = res.template lpNorm<Eigen::Infinity>() /
                     (1.0 + hx.template lpNorm<Eigen::Infinity>() + qp.g.template lpNorm<Eigen::Infinity>() +
                      at_lam.template lpNorm<Eigen::Infinity>());
  double lam_max = lb_mult.template lpNorm<Eigen::Infinity>();
  double v_max = x.template lpNorm<Eigen::Infinity>();
  Eigen::Matrix<double, M, 1> ax = Eigen::Matrix<double, M, 1>::Zero();
  if constexpr (M > 0) {
    lam_max = std::max(lam_max, row_mult.template lpNorm<Eigen::Infinity>());
    ax = qp.A * x;
    v_max = std::max(v_max, ax.template lpNorm<Eigen::Infinity>());
  }
  auto one = [&](double v, double lo, double hi, double lam) {
    const double over = std::max(v - hi, lo - v);
    const double bound_mag = std::max(std::isfinite(lo) ? std::abs(lo) : 0.0, std::isfinite(hi) ? std::abs(hi) : 0.0);
    rep.primal = std::max(rep.primal, std::max(0.0, over) / (1.0 + bound_mag));
    double wrong = 0.0;
    double comp = 0.0;
    if (lam > 0.0) {
      if (!std::isfinite(hi)) wrong = lam;
      else comp = lam * std::abs(hi - v);
    } else if (lam < 0.0) {
      if (!std::isfinite(lo)) wrong = -lam;
      else comp = -lam * std::abs(v - lo);
    }
    rep.dual = std::max(rep.dual, wrong / (1.0 + lam_max));
    rep.complementarity = std::max(rep.complementarity, comp / ((1.0 + lam_max) * (1.0 + v_max)));
  };
  for (int i = 0; i < N; ++i) one(x(i), qp.lb(i), qp.ub(i), lb_mult(i));
  for (int r = 0; r < M; ++r) one(ax(r), qp.lbA(r), qp.ubA(r), row_mult(r));
  return rep;
}

/// KKT report of the solver's current result.
template <int N, int M>
KktReport kkt(const QpProblem<N, M>& qp, const QpSolver<N, M>& s) {
  return kkt<N, M>(qp, s.x(), s.bound_multipliers(), s.row_multipliers());
}

}  // namespace usv::qp::test
