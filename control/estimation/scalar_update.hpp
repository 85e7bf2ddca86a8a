#pragma once
/// One scalar measurement fused into a Gaussian estimate: innovation gate, Kalman gain without
/// a matrix inverse, Joseph-form covariance update. O(N^2), fixed-size, no heap.
///
/// With P the covariance, h the 1 x N Jacobian, R the variance and nu the innovation:
///     S = h P h' + R,   NIS = nu^2 / S,   K = P h' / S,   x <- x + K nu,
///     P <- (I - K h) P (I - K h)' + K R K'                                  (Joseph form)
/// computed as M = (I - K h) P = P - K (P h')' (P symmetric), then P <- M - (M h') K' + R K K':
/// two rank-one updates and one matrix-vector product instead of two N x N x N products. The
/// Joseph form is symmetric and positive semi-definite for any gain and keeps positive
/// definiteness where the short form P - K h P, which subtracts two nearly equal matrices,
/// loses it in rounding; in exact arithmetic with the optimal K both are equal. The result is
/// made symmetric by computing its upper triangle and mirroring it.
///
/// Consider states (Schmidt-Kalman): the last Nc states are never estimated: their gain is set
/// to zero, so their mean and their own covariance block do not change, while their uncertainty
/// enters S and their correlations with the estimated states are updated. That gain is not the
/// optimal one, and only the Joseph form is the right covariance for it.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>

namespace usv::est {

/// Outcome of one scalar fusion. Pinned values.
enum class ScalarUpdateStatus : std::uint8_t {
  kFused = 0,            ///< x and P updated
  kRejectedByGate = 1,   ///< NIS above the gate: x and P untouched
  kBadInnovation = 2,    ///< innovation or its variance not finite, or S <= 0: untouched
};

/// What the gate saw.
struct ScalarUpdateReport {
  double innovation = 0.0;           ///< nu = z - h(x), unit of the measurement
  double innovation_variance = 0.0;  ///< S = h P h' + R, unit^2
  double nis = 0.0;                  ///< nu^2 / S (dimensionless; 0 when S is unusable)
};

/// Gates and fuses one scalar: rejected when nu^2 / S > gate_nis (pass +inf to fuse always).
/// The last Nc states are consider states (0 <= Nc < N). P must be symmetric positive
/// semi-definite, variance > 0.
template <int N, int Nc = 0>
ScalarUpdateStatus fuse_scalar(Eigen::Matrix<double, N, 1>& x, Eigen::Matrix<double, N, N>& p,
                               const Eigen::Matrix<double, 1, N>& h, double innovation, double variance,
                               double gate_nis, ScalarUpdateReport& report) {
  using Vec = Eigen::Matrix<double, N, 1>;
  using Mat = Eigen::Matrix<double, N, N>;
  // P h' and later M h' from the nonzero entries of h only (at most four of them for the
  // estimator's measurements).
  Vec ph = Vec::Zero();  // P h', N
  for (int j = 0; j < N; ++j) {
    if (h[j] != 0.0) ph.noalias() += h[j] * p.col(j);
  }
  const double s = h.dot(ph.transpose()) + variance;
  report.innovation = innovation;
  report.innovation_variance = s;
  report.nis = 0.0;
  if (!std::isfinite(innovation) || !std::isfinite(s) || !(s > 0.0) || !(variance > 0.0)) {
    return ScalarUpdateStatus::kBadInnovation;
  }
  report.nis = innovation * innovation / s;
  if (!(report.nis <= gate_nis)) {
    return ScalarUpdateStatus::kRejectedByGate;
  }
  static_assert(Nc >= 0 && Nc < N, "consider states are the last Nc < N states");
  Vec k = ph / s;  // Kalman gain, N
  if constexpr (Nc > 0) {
    k.template tail<Nc>().setZero();
  }
  x += k * innovation;
  Mat m = p;
  m.noalias() -= k * ph.transpose();  // M = (I - K h) P
  Vec mh = Vec::Zero();               // M h'
  for (int j = 0; j < N; ++j) {
    if (h[j] != 0.0) mh.noalias() += h[j] * m.col(j);
  }
  // P <- M - (M h') K' + R K K', symmetric: the upper triangle computed, the lower mirrored.
  const Vec rk = variance * k;
  for (int c = 0; c < N; ++c) {
    for (int r = 0; r <= c; ++r) {
      const double value = m(r, c) - mh[r] * k[c] + rk[r] * k[c];
      p(r, c) = value;
      p(c, r) = value;
    }
  }
  return ScalarUpdateStatus::kFused;
}

}  // namespace usv::est
